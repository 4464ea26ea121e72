# Google Benchmark programs: one per module, bench/<module>_bench.cpp. Speed is measured here,
# never asserted in tests.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE PRIMGRASP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE primgrasp::objects primgrasp::hands primgrasp::camera
    primgrasp::perception primgrasp::planner primgrasp::physics benchmark::benchmark)
  if(name STREQUAL "trial_bench")
    target_link_libraries(${name} PRIVATE primgrasp::trial)
  endif()
endforeach()
