# primgrasp::test_support: the fixtures the test suites and the benches share (tests/support/:
# random primitives and poses, random grasps, grasp fixtures and the hands, example and tracking
# scenes, the data folder, running the program). Included one way: "support/NAME.hpp".
find_package(GTest REQUIRED)
add_library(primgrasp_test_support INTERFACE)
add_library(primgrasp::test_support ALIAS primgrasp_test_support)
target_include_directories(primgrasp_test_support INTERFACE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(primgrasp_test_support INTERFACE
  PRIMGRASP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRIMGRASP_CLI="$<TARGET_FILE:primgrasp>")
target_link_libraries(primgrasp_test_support INTERFACE GTest::gtest)
