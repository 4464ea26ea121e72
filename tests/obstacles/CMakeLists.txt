# Issue 22's acceptance: plans of clouds and scenes do not drive the hand through what the
# camera saw or through a neighbour (the primgrasp command end to end, points counted here).
primgrasp_add_test_suite(obstacles primgrasp::hands)
if(TARGET obstacles_tests)
  add_dependencies(obstacles_tests primgrasp)
  target_link_libraries(obstacles_tests PRIVATE pcl_io pcl_common)
endif()
