find_package(GTest REQUIRED)
include(GoogleTest)

# primgrasp_add_test_suite(NAME LIBS...): one test program NAME_tests from tests/NAME/*_test.cpp.
function(primgrasp_add_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(${name}_tests ${sources})
  target_compile_options(${name}_tests PRIVATE -Wall -Wextra)
  target_include_directories(${name}_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(${name}_tests PRIVATE
    PRIMGRASP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PRIMGRASP_CLI="$<TARGET_FILE:primgrasp>")
  target_link_libraries(${name}_tests PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PRIMGRASP_CLI=$<TARGET_FILE:primgrasp>")
endfunction()

add_subdirectory(objects)
add_subdirectory(hands)
add_subdirectory(camera)
add_subdirectory(perception)
add_subdirectory(planner)
add_subdirectory(physics)
add_subdirectory(trial)
add_subdirectory(cli)
add_subdirectory(install)
