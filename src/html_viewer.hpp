#pragma once
/// One self-contained HTML file that shows a GLB (gltf_export.hpp) in a browser with no
/// network and no server: the GLB embedded as base64, three.js from Debian's libjs-three
/// inlined with its MIT licence notice, orbit/zoom, a side list of the grasps (clicking one
/// shows only that hand; the arrow keys step through them), toggles for the cloud and the
/// primitives. The page sets document.title to "primgrasp: N grasps" once loaded, and shows
/// an error text when WebGL is missing (docs/viewer.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace primgrasp::cli {

/// The folder of three.js: $PRIMGRASP_THREE_DIR, else Debian's /usr/share/javascript/three.
std::filesystem::path three_js_folder();

/// The page. `grasps` is grasp_list() of the result drawn, `objects` the names of the scene's
/// objects (the view frames their bodies). Throws InputError naming the file when three.js
/// cannot be read (install libjs-three).
std::string viewer_html(const std::string& glb, const nlohmann::json& grasps,
                        const std::vector<std::string>& objects, const std::string& title);

}  // namespace primgrasp::cli
