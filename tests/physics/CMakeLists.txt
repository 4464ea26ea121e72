primgrasp_add_test_suite(physics primgrasp::physics primgrasp::planner TBB::tbb)
