# libFuzzer targets, one per reader (PRIMGRASP_BUILD_FUZZERS, clang). Each is registered as a
# CTest test that fuzzes for PRIMGRASP_FUZZ_SECONDS from the seed corpus of the project's own
# examples (the example scenes, clouds and hands; fuzz/corpus/ adds small meshes and clouds); scripts/fuzz runs them longer by hand.
set(PRIMGRASP_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under CTest")

# Coverage for libFuzzer in the libraries the readers are in (objects: scene JSON and meshes;
# perception: PCD and view manifests; hands: URDF and hand descriptions).
foreach(library primgrasp_objects primgrasp_perception primgrasp_hands)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# primgrasp_add_fuzzer(NAME LIBRARY SEED_DIRS...)
function(primgrasp_add_fuzzer name library)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE PRIMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${name} PRIVATE ${library})
  set(seeds)
  foreach(dir ${ARGN})
    list(APPEND seeds "${PROJECT_SOURCE_DIR}/${dir}")
  endforeach()
  # The first folder collects what the run finds (in the build tree); the seeds are read only.
  set(found "${CMAKE_CURRENT_BINARY_DIR}/found/${name}")
  file(MAKE_DIRECTORY "${found}")
  add_test(NAME fuzz_${name}_finds_no_crash_in_bounded_time
           COMMAND fuzz_${name} -max_total_time=${PRIMGRASP_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=4096 -print_final_stats=1 "${found}" ${seeds})
  set_tests_properties(fuzz_${name}_finds_no_crash_in_bounded_time PROPERTIES
                       LABELS fuzz TIMEOUT 600)
endfunction()

primgrasp_add_fuzzer(scene primgrasp::objects examples/scenes examples/clouds)
primgrasp_add_fuzzer(pcd primgrasp::perception fuzz/corpus/pcd examples/clouds)
primgrasp_add_fuzzer(mesh primgrasp::objects fuzz/corpus/mesh)
primgrasp_add_fuzzer(urdf primgrasp::hands hands/barrett hands/gripper)
primgrasp_add_fuzzer(hand_description primgrasp::hands hands/barrett hands/gripper)
primgrasp_add_fuzzer(view_manifest primgrasp::perception examples/clouds/two_objects_views)
