# pytest of the primgrasp Python module in the build tree, as a CTest test (the data tests skip
# without PRIMGRASP_DATA, as the C++ suites do). Debian's python3-pytest.
if(NOT TARGET primgrasp_python)
  return()
endif()
add_test(NAME python_tests
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_tests PROPERTIES ENVIRONMENT
  "PYTHONPATH=$<TARGET_FILE_DIR:primgrasp_python>;PRIMGRASP_CLI=$<TARGET_FILE:primgrasp>;PRIMGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
