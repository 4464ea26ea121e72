primgrasp_add_test_suite(perception primgrasp::perception primgrasp::camera)
