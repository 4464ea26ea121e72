# End-to-end tests of the primgrasp command (run as a child process).
find_package(SQLite3 REQUIRED)
find_package(assimp REQUIRED)
primgrasp_add_test_suite(cli primgrasp::objects primgrasp::planner SQLite::SQLite3 assimp::assimp)
if(TARGET cli_tests)
  add_dependencies(cli_tests primgrasp)
  target_link_libraries(cli_tests PRIVATE pcl_io pcl_common)  # render_test reads PCD files
endif()
