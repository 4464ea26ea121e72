primgrasp_add_test_suite(camera primgrasp::camera)
