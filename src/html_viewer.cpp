#include "html_viewer.hpp"

#include <openssl/evp.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <primgrasp/objects/error.hpp>

namespace primgrasp::cli {

namespace {

std::string read_script(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(file.string() +
                     ": cannot read three.js (install Debian's libjs-three, or set "
                     "PRIMGRASP_THREE_DIR to a folder with build/three.min.js and examples/js/)");
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // Inlined in a <script> element: a literal "</script" would end it early.
  for (std::size_t at = text.find("</script"); at != std::string::npos;
       at = text.find("</script", at + 2))
    text.replace(at, 2, "<\\/");
  return text;
}

std::string base64(const std::string& bytes) {
  std::string out(4 * ((bytes.size() + 2) / 3) + 1, '\0');
  const int length = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                     reinterpret_cast<const unsigned char*>(bytes.data()),
                                     static_cast<int>(bytes.size()));
  out.resize(static_cast<std::size_t>(length));
  return out;
}

// three.js's licence (MIT), as its copyright file in libjs-three states it.
constexpr const char* kThreeLicence = R"(three.js r111 (Debian libjs-three), inlined.
The MIT License
Copyright (c) 2010-2019 three.js authors
Permission is hereby granted, free of charge, to any person obtaining a copy of this software
and associated documentation files (the "Software"), to deal in the Software without
restriction, including without limitation the rights to use, copy, modify, merge, publish,
distribute, sublicense, and/or sell copies of the Software, and to permit persons to whom the
Software is furnished to do so, subject to the following conditions:
The above copyright notice and this permission notice shall be included in all copies or
substantial portions of the Software.
THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING
BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND
NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM,
DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.)";

constexpr const char* kStyle = R"(
body { margin: 0; font: 13px sans-serif; display: flex; height: 100vh; overflow: hidden; }
#side { width: 320px; overflow: auto; background: #f2f2f2; padding: 8px; box-sizing: border-box; }
#view { flex: 1; position: relative; }
#error { color: #a00; padding: 24px; font-size: 16px; }
.grasp { cursor: pointer; padding: 4px; border-bottom: 1px solid #ddd; }
.grasp.selected { background: #cfe0f5; }
.held { color: #070; } .dropped { color: #a00; }
)";

// The page's behaviour; GRASPS, NODES and GLB_BASE64 are defined before it.
constexpr const char* kScript = R"(
(function () {
  const view = document.getElementById('view');
  function fail(message) {
    view.innerHTML = '<div id="error"></div>';
    document.getElementById('error').textContent = message;
    document.title = 'primgrasp: ' + message;
  }
  function webglAvailable() {
    try {
      const canvas = document.createElement('canvas');
      return !!(window.WebGLRenderingContext &&
                (canvas.getContext('webgl') || canvas.getContext('experimental-webgl')));
    } catch (e) { return false; }
  }
  if (!webglAvailable()) { fail('WebGL is not available in this browser: the scene cannot be shown'); return; }

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(view.clientWidth, view.clientHeight);
  renderer.setClearColor(0xffffff);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 1.0));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, 2, 1.5);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(45, view.clientWidth / view.clientHeight, 0.005, 50);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);

  const bytes = Uint8Array.from(atob(GLB_BASE64), c => c.charCodeAt(0));
  new THREE.GLTFLoader().parse(bytes.buffer, '', function (gltf) {
    scene.add(gltf.scene);
    // The loader sanitizes node names ("bottle/grasp_1" -> "bottlegrasp_1"): look them up so.
    const byName = {};
    gltf.scene.traverse(o => { if (o.name) byName[o.name] = o; });
    const node = name => byName[THREE.PropertyBinding.sanitizeNodeName(name)];
    const hands = GRASPS.map(g => node(g.node)).filter(Boolean);
    const layers = { cloud: [node('cloud')].filter(Boolean),
                     primitives: NODES.primitives.map(node).filter(Boolean) };
    gltf.scene.traverse(o => {
      if (o.isPoints) o.material.size = 2, o.material.sizeAttenuation = false;
    });

    // Frame the objects' bodies (else everything).
    gltf.scene.updateMatrixWorld(true);
    const box = new THREE.Box3();
    NODES.bodies.map(node).filter(Boolean).forEach(o => box.expandByObject(o));
    if (box.isEmpty()) box.setFromObject(gltf.scene);
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.1);
    camera.position.copy(centre).add(new THREE.Vector3(0.9, 0.75, 1.1).multiplyScalar(size));
    controls.target.copy(centre);
    controls.update();

    const list = document.getElementById('list');
    let selected = -1;
    function show(index) {
      selected = index;
      hands.forEach((h, i) => { h.visible = index < 0 || i === index; });
      Array.from(list.children).forEach((row, i) => row.classList.toggle('selected', i === index));
    }
    GRASPS.forEach((g, i) => {
      const row = document.createElement('div');
      row.className = 'grasp';
      let text = g.object + ' #' + g.rank + ' ' + g.method + ' ' + g.pregrasp +
                 ' eps ' + Number(g.epsilon).toPrecision(3) + ' vol ' + Number(g.volume).toPrecision(3);
      if (g.p_force_closure !== undefined) text += ' p(fc) ' + Number(g.p_force_closure).toFixed(2);
      row.textContent = text;
      if (g.lift) {
        const lift = document.createElement('span');
        lift.className = g.lift.held ? 'held' : 'dropped';
        lift.textContent = g.lift.held ? ' held' : ' ' + g.lift.stage;
        row.appendChild(lift);
      }
      row.onclick = () => show(selected === i ? -1 : i);
      list.appendChild(row);
    });
    document.getElementById('all').onclick = () => show(-1);
    show(hands.length ? 0 : -1);  // the best grasp first; "all hands" shows every one
    for (const key of ['cloud', 'primitives']) {
      document.getElementById('show_' + key).onchange = e => {
        layers[key].forEach(o => { o.visible = e.target.checked; });
      };
    }
    window.addEventListener('keydown', e => {
      if (!hands.length) return;
      if (e.key === 'ArrowDown' || e.key === 'ArrowRight') show((selected + 1) % hands.length);
      if (e.key === 'ArrowUp' || e.key === 'ArrowLeft') show((selected - 1 + hands.length) % hands.length);
    });
    window.addEventListener('resize', () => {
      camera.aspect = view.clientWidth / view.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(view.clientWidth, view.clientHeight);
    });
    (function animate() { requestAnimationFrame(animate); renderer.render(scene, camera); })();
    renderer.render(scene, camera);
    document.title = 'primgrasp: ' + GRASPS.length + ' grasps';
  }, function (error) { fail('the scene could not be read: ' + error); });
})();
)";

/// JSON to inline in a <script> element ("</" cannot end it early).
std::string script_json(const nlohmann::json& json) {
  std::string text = json.dump();
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 2))
    text.replace(at, 2, "<\\/");
  return text;
}

std::string escaped_html(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::filesystem::path three_js_folder() {
  const char* env = std::getenv("PRIMGRASP_THREE_DIR");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env)
                                        : std::filesystem::path("/usr/share/javascript/three");
}

std::string viewer_html(const std::string& glb, const nlohmann::json& grasps,
                        const std::vector<std::string>& objects, const std::string& title) {
  const std::filesystem::path three = three_js_folder();
  std::string page = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n<title>primgrasp: " +
                     escaped_html(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n";
  page += "<body><div id=\"side\"><b>" + escaped_html(title) +
          "</b><div><label><input type=\"checkbox\" id=\"show_cloud\" checked> cloud</label> "
          "<label><input type=\"checkbox\" id=\"show_primitives\" checked> primitives</label> "
          "<button id=\"all\">all hands</button></div><div id=\"list\"></div></div>"
          "<div id=\"view\"></div>\n";
  page += std::string("<!--\n") + kThreeLicence + "\n-->\n";
  for (const char* script : {"build/three.min.js", "examples/js/loaders/GLTFLoader.js",
                             "examples/js/controls/OrbitControls.js"})
    page += "<script>\n" + read_script(three / script) + "\n</script>\n";
  nlohmann::json nodes = {{"bodies", nlohmann::json::array()},
                          {"primitives", nlohmann::json::array()}};
  for (const std::string& object : objects) {
    nodes["bodies"].push_back(object + "/body");
    nodes["primitives"].push_back(object + "/primitives");
  }
  page += "<script>\nconst GRASPS = " + script_json(grasps) +
          ";\nconst NODES = " + script_json(nodes) + ";\nconst GLB_BASE64 = \"" + base64(glb) +
          "\";\n" + kScript + "</script>\n</body></html>\n";
  return page;
}

}  // namespace primgrasp::cli
