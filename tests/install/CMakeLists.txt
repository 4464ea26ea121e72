# The installed CMake package: install into a scratch prefix, then build and run examples/
# against it with find_package(primgrasp CONFIG).
add_test(NAME InstalledPackage.BuildsAndRunsExamples
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_installed_package.sh"
          "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/scratch")
# "packaging": not run on the sanitizer trees (scripts/test-sanitizers says why).
set_tests_properties(InstalledPackage.BuildsAndRunsExamples PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
                     LABELS packaging)
