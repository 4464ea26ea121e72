# Calls from several threads at once, compared bit for bit with serial calls; scripts/test-sanitizers
# also runs it under ThreadSanitizer, building only this suite and the libraries it calls.
primgrasp_add_test_suite(concurrency NO_PROGRAM primgrasp::planner primgrasp::perception)
