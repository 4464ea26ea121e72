# Google Benchmark programs: one per module, bench/<module>_bench.cpp. Speed is measured here,
# never asserted in tests.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_definitions(${name} PRIVATE PRIMGRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Benches time private steps too: every module's private headers (MODULE/src/*.hpp) by name.
  foreach(module objects hands camera perception planner)
    target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/${module}/src")
  endforeach()
  target_link_libraries(${name} PRIVATE primgrasp::objects primgrasp::hands primgrasp::camera
    primgrasp::perception primgrasp::planner primgrasp::physics primgrasp::io
    primgrasp::test_support benchmark::benchmark)
  if(name STREQUAL "physics_convergence_bench")
    target_link_libraries(${name} PRIVATE TBB::tbb)
  endif()
  if(name STREQUAL "trial_bench")
    target_link_libraries(${name} PRIVATE primgrasp::trial)
  endif()
endforeach()
if(TARGET batch_bench)
  target_compile_definitions(batch_bench PRIVATE PRIMGRASP_CLI="$<TARGET_FILE:primgrasp>")
  add_dependencies(batch_bench primgrasp)
endif()

# The segmentation evaluation on labelled clouds (mOSD): a program, not a benchmark. It uses
# perception's LCCP step (a private header) to run PCL's LCCP the same way as the reference.
add_executable(segmentation_eval segmentation_eval.cpp)
target_compile_options(segmentation_eval PRIVATE -Wall -Wextra)
target_include_directories(segmentation_eval PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_link_libraries(segmentation_eval PRIVATE primgrasp::perception)
