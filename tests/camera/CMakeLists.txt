primgrasp_add_test_suite(camera primgrasp::camera)
if(TARGET camera_tests)
  target_link_libraries(camera_tests PRIVATE pcl_io)  # the tests read PCD files with PCL itself
endif()
