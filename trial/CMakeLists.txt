primgrasp_add_module(trial)
# The trial code joins camera, perception, planner and physics and sits above them all
# (design.md section 1).
target_link_libraries(primgrasp_trial
  PUBLIC primgrasp::objects primgrasp::hands primgrasp::camera primgrasp::perception
         primgrasp::planner primgrasp::physics
  PRIVATE TBB::tbb)

# The generator of examples/trials/ (its meshes and thesis_objects.json); tests/trial checks
# that the committed files are what it writes.
add_executable(make_thesis_objects "${PROJECT_SOURCE_DIR}/examples/trials/make_thesis_objects.cpp")
target_compile_options(make_thesis_objects PRIVATE -Wall -Wextra)
target_link_libraries(make_thesis_objects PRIVATE primgrasp::trial)
