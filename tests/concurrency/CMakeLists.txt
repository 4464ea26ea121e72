# Calls from several threads at once, compared bit for bit with serial calls; scripts/test-sanitizers
# also runs it under ThreadSanitizer.
primgrasp_add_test_suite(concurrency primgrasp::planner primgrasp::perception)
