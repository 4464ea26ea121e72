primgrasp_add_test_suite(physics primgrasp::physics primgrasp::planner TBB::tbb)
# culled_compound_test builds Bullet shapes to check the culling's bound against Bullet's AABBs.
target_link_libraries(physics_tests PRIVATE ${BULLET_LIBRARIES})
target_include_directories(physics_tests SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
