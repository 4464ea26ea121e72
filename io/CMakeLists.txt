# primgrasp::io: the inputs of a plan read from files (scene, mesh, cloud) and the result
# JSONs (plan, compare, moveit_msgs/Grasp-shaped), shared by the command and the Python module.
primgrasp_add_module(io)
target_link_libraries(primgrasp_io
  PUBLIC primgrasp::objects primgrasp::hands primgrasp::perception primgrasp::planner
         nlohmann_json::nlohmann_json
  PRIVATE urdfdom::urdfdom_model)
