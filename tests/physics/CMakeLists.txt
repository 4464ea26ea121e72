primgrasp_add_test_suite(physics primgrasp::physics primgrasp::planner TBB::tbb)
# The white-box load stall test builds a HandRig, whose header is Bullet's.
target_include_directories(physics_tests SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(physics_tests PRIVATE ${BULLET_LIBRARIES})
