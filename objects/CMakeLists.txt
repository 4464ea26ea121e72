primgrasp_add_module(objects)
target_link_libraries(primgrasp_objects
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp)
