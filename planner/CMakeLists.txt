primgrasp_add_module(planner)
target_link_libraries(primgrasp_planner
  PUBLIC primgrasp::objects primgrasp::hands
  PRIVATE fcl octomap Qhull::qhull_r TBB::tbb)
