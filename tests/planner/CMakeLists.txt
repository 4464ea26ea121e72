primgrasp_add_test_suite(planner primgrasp::planner)
