# End-to-end tests of the primgrasp command (run as a child process).
find_package(SQLite3 REQUIRED)
find_package(assimp REQUIRED)
primgrasp_add_test_suite(cli primgrasp::objects primgrasp::planner SQLite::SQLite3 assimp::assimp)
if(TARGET cli_tests)
  add_dependencies(cli_tests primgrasp)
  # render_test reads PCD files; pcl_console_test calls PCL's reader and hull directly
  target_link_libraries(cli_tests PRIVATE pcl_io pcl_common pcl_surface)
endif()
