#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/trial/truth_scene.hpp>
#include <sstream>
#include <string>

namespace primgrasp::trial {

namespace {

bool names_data_folder(const nlohmann::json& object) {
  if (!object.is_object()) return false;
  const auto mesh = object.find("mesh");
  return mesh != object.end() && mesh->is_string() &&
         mesh->get<std::string>().rfind(kDataPrefix, 0) == 0;
}

}  // namespace

Scene load_truth_scene(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  if (in) text << in.rdbuf();
  // Only a file that names the data folder is rewritten; every other file, and every error
  // (missing, not JSON, a bad field), is load_scene's.
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (!in || j.is_discarded() || !j.is_object() || !j.contains("objects") ||
      !j["objects"].is_array())
    return load_scene(file);
  nlohmann::json resolved = j;
  const char* data = std::getenv("PRIMGRASP_DATA");
  for (std::size_t i = 0; i < resolved["objects"].size(); ++i) {
    nlohmann::json& object = resolved["objects"][i];
    if (!names_data_folder(object)) continue;
    if (data == nullptr || *data == '\0')
      throw InputError(file.string() + ": objects[" + std::to_string(i) +
                       "].mesh: names $PRIMGRASP_DATA, which is not set (export "
                       "PRIMGRASP_DATA=<the shared data folder>)");
    const std::string mesh = object["mesh"].get<std::string>();
    object["mesh"] =
        (std::filesystem::path(data) / mesh.substr(std::string(kDataPrefix).size())).string();
  }
  return scene_from_json(resolved, file.string(), file.parent_path());
}

}  // namespace primgrasp::trial
