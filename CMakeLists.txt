# ctbarig: headless multibody test rig for twist-beam rear axles.
cmake_minimum_required(VERSION 3.18)
project(ctbarig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CTBARIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The libFuzzer targets of tests/fuzz/ (tools/fuzz, tools/test): the library instrumented for
# coverage, ASan and UBSan; only the library and the targets are built in such a tree.
option(CTBARIG_FUZZ "Build the libFuzzer targets (tests/fuzz/; needs clang)" OFF)

add_compile_options(-Wall -Wextra -Werror)
# POSIX 2008 and M_PI under strict C11.
add_compile_definitions(_DEFAULT_SOURCE)
if(CTBARIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CTBARIG_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CTBARIG_FUZZ=ON needs clang's libFuzzer: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
# Plots (src/output/plot.c); the memcairo device (PNG) is in plplot-driver-cairo.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo) # the PNG plots' page (extcairo): headers, dlopen
# Frames (src/render/): PNG files written with libpng (the tests read them back with it too),
# OpenGL 3.3 core in an off-screen OSMesa context (libosmesa6, llvmpipe: no GPU, no display).
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# Their image data compressed by libdeflate (libdeflate-dev: faster and smaller than zlib there).
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# The frames' text (src/render/font.c): FreeType (libfreetype-dev) with DejaVu Sans (fonts-dejavu-core).
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Meshes from assets/ (src/model/mesh.c), loaded with dlopen: its headers only at build time.
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
string(REGEX MATCH "^[0-9]+" ASSIMP_SOVERSION "${ASSIMP_VERSION}")
find_package(Threads REQUIRED)
# Design studies' optimiser (src/study/optimise.c): Debian libnlopt-dev.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# Run and study reports (src/report/): the page as a libxml2 HTML tree (escaping, SVG
# embedding), GLib's base64 and UTF-8 repair.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(GLIB REQUIRED IMPORTED_TARGET glib-2.0)
# The study report reads results.csv (quoted messages) with libcsv (Debian libcsv-dev, no .pc).
find_path(LIBCSV_INCLUDE_DIR csv.h REQUIRED)
find_library(LIBCSV_LIBRARY NAMES csv REQUIRED)

# Everything but main.c is one library, so the tests link the same code the CLI runs.
file(GLOB CTBARIG_C_SOURCES CONFIGURE_DEPENDS
  src/spec/*.c src/model/*.c src/physics/*.c src/elements/*.c
  src/sim/*.c src/scenario/*.c src/channels/*.c src/output/*.c src/ccx/*.c src/compare/*.c src/render/*.c src/util/*.c src/propfile/*.c
  src/study/*.c src/cli/*.c src/run/*.c src/report/*.c)
# The renderer (src/render/gl.c) is a module of its own, the one part linked with OSMesa (and
# through it LLVM): src/render/gl_load.c loads it with dlopen for --frames only, so no other
# run maps them. assimp is loaded the same way by src/model/mesh.c for rigs with meshes. Check
# with `readelf -d build/ctbarig`: neither is NEEDED.
list(REMOVE_ITEM CTBARIG_C_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/render/gl.c)
add_library(ctbarig_gl MODULE src/render/gl.c)
target_include_directories(ctbarig_gl PRIVATE src)
target_link_libraries(ctbarig_gl PRIVATE PkgConfig::OSMESA m)
set_target_properties(ctbarig_gl PROPERTIES C_VISIBILITY_PRESET hidden)
add_library(ctbacore STATIC ${CTBARIG_C_SOURCES} src/physics/bullet.cc)
add_dependencies(ctbacore ctbarig_gl)
target_include_directories(ctbacore PUBLIC src)
target_include_directories(ctbacore PRIVATE ${ASSIMP_INCLUDE_DIRS})
# Bullet's headers are only seen by the one C++ bridge file (clang has no -Wclass-memaccess).
set_source_files_properties(src/physics/bullet.cc PROPERTIES
  COMPILE_OPTIONS "-Wno-unused-parameter;-Wno-deprecated-copy;$<$<CXX_COMPILER_ID:GNU>:-Wno-class-memaccess>")
# The row solve is the step's arithmetic: -O3 vectorises its fixed-size loops (no -ffast-math:
# the same operations in the same order, the same numbers; tools/bench --steps measures it).
set_source_files_properties(src/physics/rowsolve.c PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release,RelWithDebInfo>:-O3>")
set_source_files_properties(src/render/gl_load.c PROPERTIES
  COMPILE_DEFINITIONS "CTBARIG_GL_MODULE=\"$<TARGET_FILE:ctbarig_gl>\"")
# `ctbarig --version` (src/cli/version.c): the version above, the git revision at configure
# time, the libraries' versions as built against.
execute_process(COMMAND git describe --always --dirty --abbrev=12 WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE CTBARIG_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CTBARIG_GIT_REVISION)
  set(CTBARIG_GIT_REVISION "unknown")
endif()
set_source_files_properties(src/cli/version.c PROPERTIES COMPILE_DEFINITIONS
  "CTBARIG_VERSION=\"${PROJECT_VERSION}\";CTBARIG_GIT_REVISION=\"${CTBARIG_GIT_REVISION}\";CTBARIG_BULLET_VERSION=\"${BULLET_VERSION}\";CTBARIG_OSMESA_VERSION=\"${OSMESA_VERSION}\";CTBARIG_ASSIMP_SONAME=\"libassimp.so.${ASSIMP_SOVERSION}\"")
set_source_files_properties(src/model/mesh.c PROPERTIES
  COMPILE_DEFINITIONS "CTBARIG_ASSIMP_SONAME=\"libassimp.so.${ASSIMP_SOVERSION}\"")
target_link_libraries(ctbacore PUBLIC PkgConfig::BULLET PkgConfig::YAML PkgConfig::JANSSON PkgConfig::LAPACKE
  PkgConfig::PLPLOT PkgConfig::PNG PkgConfig::DEFLATE PkgConfig::FREETYPE PkgConfig::NLOPT PkgConfig::LIBXML2 PkgConfig::GLIB ${LIBCSV_LIBRARY} Threads::Threads ${CMAKE_DL_LIBS} m)
target_include_directories(ctbacore PRIVATE ${CAIRO_INCLUDE_DIRS}) # cairo itself is loaded with dlopen (plot.c)

if(CTBARIG_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_executable(ctbarig src/main.c)
target_link_libraries(ctbarig PRIVATE ctbacore)
set_target_properties(ctbarig PROPERTIES LINKER_LANGUAGE CXX)

enable_testing()
add_subdirectory(tests)

# The per-step benchmark tools/bench runs (not a test).
add_executable(bench_step tools/bench_step.c)
target_link_libraries(bench_step PRIVATE ctbacore)
set_target_properties(bench_step PROPERTIES LINKER_LANGUAGE CXX)
