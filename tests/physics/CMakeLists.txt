primgrasp_add_test_suite(physics primgrasp::physics primgrasp::planner TBB::tbb)
# The white-box tests build Bullet objects: the load stall's HandRig, and the culled compounds'
# shapes, whose bounds are checked against Bullet's own AABBs.
target_include_directories(physics_tests SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(physics_tests PRIVATE ${BULLET_LIBRARIES})
