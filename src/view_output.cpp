#include "view_output.hpp"

#include "html_viewer.hpp"
#include "output.hpp"

namespace primgrasp::cli {

void ViewOptions::add_to(CLI::App* command) {
  command->add_option("--export", glb,
                      "also write the scene and the grasps as glTF 2.0 binary (.glb)");
  command->add_option("--html", html,
                      "also write a self-contained viewer page (.html; opens from file://)");
}

void write_views(const ViewOptions& options, const ViewContent& content, const HandModel& hand) {
  if (!options.any()) return;
  const std::string glb = gltf_binary(content, hand);
  if (!options.glb.empty()) write_output(options.glb, glb);
  if (!options.html.empty()) {
    const nlohmann::json grasps = grasp_list(content.result);
    std::string title = std::to_string(grasps.size()) + " grasps";
    if (content.result.contains("hand"))
      title += " (" + content.result.at("hand").get<std::string>() + ")";
    std::vector<std::string> objects;
    for (const Object& object : content.scene.objects) objects.push_back(object.name);
    write_output(options.html, viewer_html(glb, grasps, objects, title));
  }
}

}  // namespace primgrasp::cli
