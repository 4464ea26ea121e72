primgrasp_add_test_suite(objects primgrasp::objects)
