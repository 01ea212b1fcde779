# Every tests/test_<module>.c is one ctest test, linked against the same library the CLI uses.
# Tests run from the source tree so they can read rigs/ and tests/data/.
file(GLOB CTBARIG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${CTBARIG_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ctbacore)
  if(name STREQUAL "test_plot")
    target_link_libraries(${name} PRIVATE PkgConfig::CAIRO) # it draws with extcairo itself
  endif()
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  target_compile_definitions(${name} PRIVATE
    CTBARIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CTBARIG_BINARY="$<TARGET_FILE:ctbarig>")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# test_report skips (exit 77) only when chromium is not installed, and says so loudly.
set_tests_properties(test_report PROPERTIES SKIP_RETURN_CODE 77)
