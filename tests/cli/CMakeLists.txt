# End-to-end tests of the primgrasp command (run as a child process).
primgrasp_add_test_suite(cli primgrasp::objects primgrasp::planner)
if(TARGET cli_tests)
  add_dependencies(cli_tests primgrasp)
  target_link_libraries(cli_tests PRIVATE pcl_io pcl_common)  # render_test reads PCD files
endif()
