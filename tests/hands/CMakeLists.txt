primgrasp_add_test_suite(hands primgrasp::hands)
