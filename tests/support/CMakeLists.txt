# primgrasp::test_support: the fixtures the test suites and the benches share (tests/support/:
# random primitives and poses, random grasps, grasp fixtures and the hands, example and tracking
# scenes, the data folder, running the program). Included one way: "support/NAME.hpp".
find_package(GTest REQUIRED)
# primgrasp::test_data: the same headers without the program's path (PRIMGRASP_CLI), for suites
# that never run it: naming the program's file makes every suite that links it build the program
# and all it links (camera, io, physics, trial), which the TSan stage does not need.
add_library(primgrasp_test_data INTERFACE)
add_library(primgrasp::test_data ALIAS primgrasp_test_data)
target_include_directories(primgrasp_test_data INTERFACE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(primgrasp_test_data INTERFACE
  PRIMGRASP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(primgrasp_test_data INTERFACE GTest::gtest)
add_library(primgrasp_test_support INTERFACE)
add_library(primgrasp::test_support ALIAS primgrasp_test_support)
target_compile_definitions(primgrasp_test_support INTERFACE PRIMGRASP_CLI="$<TARGET_FILE:primgrasp>")
target_link_libraries(primgrasp_test_support INTERFACE primgrasp::test_data)
