# The io library: the moveit_msgs/Grasp JSON (API and `plan --format moveit`).
primgrasp_add_test_suite(io primgrasp::io primgrasp::hands urdfdom::urdfdom_model)
if(TARGET io_tests)
  add_dependencies(io_tests primgrasp)
endif()
