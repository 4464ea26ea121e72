# A real single-node Slurm started by the test on localhost (skipped, with the reason, where it
# cannot start).
add_test(NAME SlurmBatch.JobArrayMergedEqualsTheLocalBatch
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.sh" "$<TARGET_FILE:primgrasp>"
          "${PROJECT_SOURCE_DIR}")
set_tests_properties(SlurmBatch.JobArrayMergedEqualsTheLocalBatch PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 300)
