find_package(GTest REQUIRED)
include(GoogleTest)

# primgrasp_add_test_suite(NAME [NO_PROGRAM] LIBS...): one test program NAME_tests from
# tests/NAME/*_test.cpp. NO_PROGRAM: the suite never runs the primgrasp program and is built
# without it (primgrasp::test_data instead of primgrasp::test_support, and no PRIMGRASP_CLI in
# the tests' environment: a genex naming the program in the discovery step depends on it too).
function(primgrasp_add_test_suite name)
  cmake_parse_arguments(PARSE_ARGV 1 suite "NO_PROGRAM" "" "")
  set(support primgrasp::test_support)
  if(suite_NO_PROGRAM)
    set(support primgrasp::test_data)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE ${suite_UNPARSED_ARGUMENTS} ${support} GTest::gmock
                        GTest::gtest_main)
  # White-box tests reach the module's private headers (NAME/src/*.hpp) by name.
  if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/${name}/src")
    target_include_directories(${name}_tests PRIVATE "${PROJECT_SOURCE_DIR}/${name}/src")
  endif()
  if(suite_NO_PROGRAM)
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "PRIMGRASP_CLI=$<TARGET_FILE:primgrasp>")
  endif()
endfunction()

add_subdirectory(objects)
add_subdirectory(hands)
add_subdirectory(camera)
add_subdirectory(perception)
add_subdirectory(planner)
add_subdirectory(io)
add_subdirectory(physics)
add_subdirectory(trial)
add_subdirectory(cli)
add_subdirectory(obstacles)
add_subdirectory(python)
add_subdirectory(concurrency)
add_subdirectory(slurm)
add_subdirectory(viewer)
add_subdirectory(install)

# The code follows the root .clang-format (scripts/check-format: clang-format --dry-run --Werror
# over the tracked C++ files; skipped without clang-format or outside a git checkout).
add_test(NAME Format.TrackedCppFilesFollowClangFormat
  COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-format" "${PROJECT_SOURCE_DIR}")
set_tests_properties(Format.TrackedCppFilesFollowClangFormat PROPERTIES SKIP_RETURN_CODE 77)

# Every public header is used outside its module (scripts/check-public-headers; the others
# belong in MODULE/src/).
add_test(NAME Headers.EveryPublicHeaderIsIncludedOutsideItsModule
  COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-public-headers" "${PROJECT_SOURCE_DIR}")
set_tests_properties(Headers.EveryPublicHeaderIsIncludedOutsideItsModule
  PROPERTIES SKIP_RETURN_CODE 77)
