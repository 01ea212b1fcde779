# The libFuzzer targets (CTBARIG_FUZZ=ON; run them with tools/fuzz, tools/test runs each for a
# bounded time). Every tests/fuzz/fuzz_<name>.c is one target, linked with the sandbox
# (sandbox.c) whose read guard needs open and fopen wrapped.
file(GLOB CTBARIG_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${CTBARIG_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} sandbox.c)
  target_link_libraries(${name} PRIVATE ctbacore)
  target_compile_definitions(${name} PRIVATE CTBARIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer -Wl,--wrap=open,--wrap=fopen)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()
