# The HTML viewer in a real headless Chromium (skipped, with the reason, where it is absent).
add_test(NAME Viewer.BrowserShowsTheGraspsOfTheBottleAndTheMug
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh" "$<TARGET_FILE:primgrasp>"
          "${PROJECT_SOURCE_DIR}")
set_tests_properties(Viewer.BrowserShowsTheGraspsOfTheBottleAndTheMug PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 600)
