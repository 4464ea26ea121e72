// The glTF export and the HTML viewer of plan, compare, extract and view, read back with
// assimp's importer (an independent reader of the GLB).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

namespace fs = std::filesystem;
using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;
const std::string kBottle = kSource + "/examples/scenes/bottle.json";
const std::string kBottleCloud = kSource + "/examples/clouds/bottle.pcd";

fs::path scratch(const std::string& name) { return primgrasp::testing::scratch_dir("view") / name; }

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every node of the GLB by name, with its transform relative to the node input_frame (the
/// input's frame).
struct Glb {
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  std::map<std::string, std::pair<const aiNode*, aiMatrix4x4>> nodes;

  explicit Glb(const fs::path& file) {
    scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
    if (scene == nullptr) return;
    walk(scene->mRootNode, aiMatrix4x4(), false);
  }
  void walk(const aiNode* node, aiMatrix4x4 T, bool below_input_frame) {
    const std::string name = node->mName.C_Str();
    if (below_input_frame) T = T * node->mTransformation;
    nodes[name] = {node, T};
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      walk(node->mChildren[c], T, below_input_frame || name == "input_frame");
  }
  bool has(const std::string& name) const { return nodes.count(name) > 0; }
  /// The node's vertices in the input frame (its own meshes, not its children's).
  std::vector<Eigen::Vector3d> vertices(const std::string& name) const {
    std::vector<Eigen::Vector3d> out;
    const auto& [node, T] = nodes.at(name);
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = T * mesh->mVertices[v];
        out.emplace_back(p.x, p.y, p.z);
      }
    }
    return out;
  }
  /// Distance from p to the node's triangles (input frame).
  double distance_to_triangles(const std::string& name, const Eigen::Vector3d& p) const {
    const auto& [node, T] = nodes.at(name);
    double best = 1e9;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        if (mesh->mFaces[f].mNumIndices != 3) continue;
        Eigen::Vector3d v[3];
        for (int k = 0; k < 3; ++k) {
          const aiVector3D q = T * mesh->mVertices[mesh->mFaces[f].mIndices[k]];
          v[k] = {q.x, q.y, q.z};
        }
        best = std::min(best, point_triangle_distance(p, v[0], v[1], v[2]));
      }
    }
    return best;
  }
  static double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    // Dense barycentric sampling is exact enough here (1 mm tolerance, mm-sized triangles are
    // not assumed): project onto the plane, clamp to the triangle by its edges.
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.squaredNorm() < 1e-30) return (p - a).norm();
    const Eigen::Vector3d q = p - (p - a).dot(n) / n.squaredNorm() * n;
    auto inside = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
      return (y - x).cross(q - x).dot(n) >= 0;
    };
    if (inside(a, b) && inside(b, c) && inside(c, a)) return (p - q).norm();
    auto segment = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
      const double t = std::clamp((p - x).dot(y - x) / (y - x).squaredNorm(), 0.0, 1.0);
      return (p - (x + t * (y - x))).norm();
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
  }
};

Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

TEST(CliView, PlanExportHasTheNamedNodesOfTheDesign) {
  const fs::path glb = scratch("bottle.glb");
  const auto run =
      run_cli("plan '" + kBottle + "' --method both --json --export '" + glb.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  const Glb file(glb);
  ASSERT_NE(file.scene, nullptr) << file.importer.GetErrorString();
  for (const char* name : {"input_frame", "table", "bottle/body", "bottle/primitives"})
    EXPECT_TRUE(file.has(name)) << name;
  const auto& grasps = result.at("objects").at(0).at("grasps");
  ASSERT_FALSE(grasps.empty());
  for (const auto& grasp : grasps) {
    const std::string node = "bottle/grasp_" + std::to_string(grasp.at("rank").get<int>());
    EXPECT_TRUE(file.has(node)) << node;
    for (const char* part : {"/contacts", "/cones", "/approach", "/bh_palm_link"})
      EXPECT_TRUE(file.has(node + part)) << node + part;
  }
  EXPECT_FALSE(file.has("bottle/grasp_" + std::to_string(grasps.size() + 1)));
  EXPECT_FALSE(file.has("cloud"));  // a scene has no cloud
}

TEST(CliView, EveryContactLiesOnItsLinksExportedGeometry) {
  for (const std::string scene : {"bottle", "box", "soccer_ball"}) {
    const fs::path glb = scratch(scene + "_contacts.glb");
    const auto run = run_cli("plan '" + kSource + "/examples/scenes/" + scene +
                             ".json' --json --top-k 3 --export '" + glb.string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
    const nlohmann::json result = nlohmann::json::parse(run.out);
    const Glb file(glb);
    ASSERT_NE(file.scene, nullptr);
    const std::string object = result.at("objects").at(0).at("name");
    int checked = 0;
    for (const auto& grasp : result.at("objects").at(0).at("grasps")) {
      const std::string node = object + "/grasp_" + std::to_string(grasp.at("rank").get<int>());
      for (const auto& contact : grasp.at("contacts")) {
        const std::string link = node + "/" + contact.at("link").get<std::string>();
        ASSERT_TRUE(file.has(link)) << link;
        // The contact is on the object surface, within the contact band (0.2 mm) of the link;
        // the exported link (float vertices) must be within 1 mm of it.
        EXPECT_LT(file.distance_to_triangles(link, vec(contact.at("position"))), 1e-3) << link;
        ++checked;
      }
    }
    EXPECT_GT(checked, 2) << scene;
  }
}

TEST(CliView, CloudNodeHoldsEveryFinitePointOfTheCloud) {
  const fs::path glb = scratch("cloud.glb");
  const auto run = run_cli("extract '" + kBottleCloud + "' --json --export '" + glb.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(kBottleCloud, cloud), 0);
  std::size_t finite = 0;
  for (const auto& p : cloud.points)
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  const Glb file(glb);
  ASSERT_NE(file.scene, nullptr);
  ASSERT_TRUE(file.has("cloud"));
  EXPECT_EQ(file.vertices("cloud").size(), finite);
  EXPECT_TRUE(file.has("object_0/primitives"));
  EXPECT_TRUE(file.has("table"));
}

TEST(CliView, AssetExtrasSayHowTheFrameMapsOntoGltf) {
  const fs::path glb = scratch("extras.glb");
  ASSERT_EQ(run_cli("plan '" + kBottle + "' --export '" + glb.string() + "'").status, 0);
  const std::string bytes = slurp(glb);
  ASSERT_GT(bytes.size(), 20u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  const nlohmann::json document = nlohmann::json::parse(bytes.substr(20, length));
  const auto& extras = document.at("asset").at("extras");
  EXPECT_EQ(extras.at("frame"), "table");
  EXPECT_EQ(extras.at("units"), "m");
  // The table frame's +z (the table normal) is glTF's +y.
  const auto& R = extras.at("T_gltf_input");
  EXPECT_NEAR(R.at(1).at(2).get<double>(), 1.0, 1e-12);
}

TEST(CliView, HtmlIsOneSelfContainedFile) {
  const fs::path html = scratch("bottle.html");
  ASSERT_EQ(run_cli("plan '" + kBottle + "' --method both --html '" + html.string() + "'").status,
            0);
  const std::string page = slurp(html);
  EXPECT_THAT(page, HasSubstr("The MIT License"));
  EXPECT_THAT(page, HasSubstr("GLB_BASE64"));
  EXPECT_THAT(page, HasSubstr("THREE.GLTFLoader"));
  EXPECT_THAT(page, HasSubstr("THREE.OrbitControls"));
  const std::regex remote(R"((src|href)\s*=\s*["']?https?:|import\s*\(?\s*["']https?:)",
                          std::regex::icase);
  EXPECT_FALSE(std::regex_search(page, remote));
}

TEST(CliView, ViewOfASavedResultWritesTheSameGlbAsThePlan) {
  for (const std::string& args : {std::string("plan '") + kBottle + "' --method both",
                                  std::string("compare '") + kBottle + "'"}) {
    const fs::path direct = scratch("direct.glb"), saved = scratch("saved.json"),
                   again = scratch("again.glb");
    ASSERT_EQ(
        run_cli(args + " -o '" + saved.string() + "' --export '" + direct.string() + "'").status,
        0);
    const auto view = run_cli("view '" + saved.string() + "' --export '" + again.string() + "'");
    ASSERT_EQ(view.status, 0) << view.err;
    EXPECT_EQ(slurp(direct), slurp(again)) << args;
  }
}

TEST(CliView, ViewOfASavedCloudPlanDrawsItsCloudAndGrasps) {
  const fs::path saved = scratch("cloud_plan.json"), glb = scratch("cloud_plan.glb");
  ASSERT_EQ(run_cli("plan '" + kBottleCloud + "' -o '" + saved.string() + "'").status, 0);
  const auto view = run_cli("view '" + saved.string() + "' --export '" + glb.string() + "'");
  ASSERT_EQ(view.status, 0) << view.err;
  const Glb file(glb);
  ASSERT_NE(file.scene, nullptr);
  EXPECT_TRUE(file.has("cloud"));
  EXPECT_TRUE(file.has("object_0/grasp_1"));
}

TEST(CliView, TrialExportDrawsEveryExecutedGraspOnTheTrueScene) {
  const fs::path truth = scratch("trial_truth.json");
  {
    // One object of the thesis set, so the trial stays short.
    std::ifstream in(kSource + "/examples/trials/thesis_objects.json");
    nlohmann::json scene = nlohmann::json::parse(in);
    nlohmann::json box;
    for (const auto& object : scene.at("objects"))
      if (object.at("name") == "box") box = object;
    ASSERT_FALSE(box.is_null());
    scene["objects"] = nlohmann::json::array({box});
    std::ofstream(truth) << scene.dump();
  }
  const fs::path glb = scratch("trial.glb");
  const auto run =
      run_cli("trial '" + truth.string() + "' --trials 1 --json --export '" + glb.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Glb file(glb);
  ASSERT_NE(file.scene, nullptr) << file.importer.GetErrorString();
  EXPECT_TRUE(file.has("table"));
  EXPECT_TRUE(file.has("box/body"));
  // Trial 1: the heuristic's executed grasp is rank 1, the planner's rank 2.
  const nlohmann::json result = nlohmann::json::parse(run.out);
  const auto& trial = result.at("objects").at(0).at("runs").at(0);
  EXPECT_EQ(file.has("box/grasp_1"), !trial.at("heuristic").at("grasp").is_null());
  EXPECT_EQ(file.has("box/grasp_2"), !trial.at("planner").at("grasp").is_null());
}

TEST(CliView, BadInputGivesOneLineAndStatusTwo) {
  const fs::path not_result = scratch("not_result.json");
  std::ofstream(not_result) << "[1, 2, 3]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"view /no/such.json --html /tmp/x.html", "/no/such.json: cannot open"},
      {"view '" + not_result.string() + "' --html /tmp/x.html",
       "not a JSON result of plan, compare or extract"},
      {"view '" + not_result.string() + "'", "give --html FILE.html and/or --export FILE.glb"},
      {"plan '" + kBottle + "' --html /no/such/folder/x.html", "/no/such/folder/x.html"},
  };
  for (const auto& [args, message] : cases) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_THAT(run.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
  }
}

}  // namespace
