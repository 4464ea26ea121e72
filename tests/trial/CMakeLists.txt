primgrasp_add_test_suite(trial primgrasp::trial)
if(TARGET trial_tests)
  add_dependencies(trial_tests make_thesis_objects)
endif()
