#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/json_input.hpp>
#include <primgrasp/perception/view_manifest.hpp>
#include <sstream>

namespace primgrasp::perception {

namespace {

// The numbers of a JSON array of exactly `size` finite numbers.
std::vector<double> finite_numbers(const nlohmann::json& json, std::size_t size,
                                   const std::string& where, const std::string& what) {
  if (!json.is_array() || json.size() != size) {
    throw InputError(where + ": must be " + what + " (" + std::to_string(size) + " numbers), got " +
                     json.dump());
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < size; ++i) {
    if (!json[i].is_number()) {
      throw InputError(where + "[" + std::to_string(i) + "]: must be a number, got " +
                       json[i].dump());
    }
    const double value = json[i].get<double>();
    if (!std::isfinite(value)) {
      throw InputError(where + "[" + std::to_string(i) + "]: must be finite, got " +
                       format_number(value));
    }
    values.push_back(value);
  }
  return values;
}

const nlohmann::json& member(const nlohmann::json& object, const char* key,
                             const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end()) throw InputError(where + "." + key + ": missing");
  return *found;
}

}  // namespace

void validate_pose(const Eigen::Isometry3d& T, const std::string& where) {
  if (!T.matrix().allFinite()) throw InputError(where + ": the pose must be finite");
  const Eigen::Matrix3d R = T.linear();
  const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > 1e-6 || R.determinant() < 0.0) {
    throw InputError(where + ": the rotation must be orthonormal with determinant +1 (within " +
                     "1e-6), got deviation " + format_number(error) + " and determinant " +
                     format_number(R.determinant()));
  }
}

ViewSequence load_view_sequence(const std::filesystem::path& manifest) {
  const std::string name = manifest.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(manifest, error)) {
    throw InputError(name + ": cannot read the view manifest: no such file");
  }
  std::ifstream in(manifest);
  const nlohmann::json json = parse_json_input(in, name);
  ViewSequence sequence;
  const nlohmann::json* views = &json;
  std::string prefix = "views";
  bool clouds_in_world = false;
  if (json.is_object()) {
    if (json.contains("frame")) {
      const nlohmann::json& frame = json["frame"];
      if (!frame.is_string() || (frame != "camera" && frame != "scene")) {
        throw InputError(name +
                         ": frame: must be \"camera\" or \"scene\" (the clouds' frame), got " +
                         frame.dump());
      }
      clouds_in_world = frame == "scene";
    }
    if (json.contains("world_frame")) {
      if (!json["world_frame"].is_string()) {
        throw InputError(name + ": world_frame: must be a string, got " +
                         json["world_frame"].dump());
      }
      sequence.frame = json["world_frame"].get<std::string>();
    }
    views = &member(json, "views", name + ": (top level)");
  } else {
    prefix = "";
  }
  if (!views->is_array()) {
    throw InputError(name + ": " + (prefix.empty() ? "(top level)" : prefix) +
                     ": must be a list of views, got " + views->dump());
  }
  if (views->empty()) {
    throw InputError(name + ": " + (prefix.empty() ? "(top level)" : prefix) +
                     ": must hold at least one view, got none");
  }
  const std::filesystem::path folder = manifest.parent_path();
  for (std::size_t i = 0; i < views->size(); ++i) {
    const std::string where = name + ": " + prefix + "[" + std::to_string(i) + "]";
    const nlohmann::json& entry = (*views)[i];
    if (!entry.is_object()) throw InputError(where + ": must be an object, got " + entry.dump());
    const nlohmann::json& file = member(entry, "file", where);
    if (!file.is_string() || file.get<std::string>().empty()) {
      throw InputError(where + ".file: must be a file name, got " + file.dump());
    }
    const nlohmann::json& pose = member(entry, "pose", where);
    if (!pose.is_object()) throw InputError(where + ".pose: must be an object, got " + pose.dump());
    const auto position = finite_numbers(member(pose, "position", where + ".pose"), 3,
                                         where + ".pose.position", "a position [x, y, z]");
    const auto q = finite_numbers(member(pose, "orientation", where + ".pose"), 4,
                                  where + ".pose.orientation", "a quaternion [x, y, z, w]");
    // [x, y, z, w] in files (docs/design.md 2); Eigen's constructor takes w first.
    Eigen::Quaterniond orientation(q[3], q[0], q[1], q[2]);
    const double norm = orientation.norm();
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
      throw InputError(where + ".pose.orientation: must be a unit quaternion [x, y, z, w] (norm " +
                       "within " + format_number(kUnitQuaternionTolerance) + " of 1), got norm " +
                       format_number(norm));
    }
    orientation.normalize();
    View view;
    view.T_world_camera.linear() = orientation.toRotationMatrix();
    view.T_world_camera.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
    const std::filesystem::path relative = file.get<std::string>();
    view.file = relative.is_absolute() ? relative : folder / relative;
    if (!std::filesystem::is_regular_file(view.file, error)) {
      throw InputError(where + ".file: " + view.file.string() + ": no such file");
    }
    try {
      view.cloud = load_cloud(view.file);
    } catch (const InputError& e) {
      throw InputError(where + ".file: " + e.what());
    }
    if (clouds_in_world) {
      // Into the camera frame, as a sensor gives them (VIEWPOINT identity).
      const Eigen::Affine3f T_camera_world = view.T_world_camera.inverse().cast<float>();
      for (auto& point : view.cloud.points)
        point.getVector3fMap() = T_camera_world * point.getVector3fMap();
      view.cloud.sensor_origin_ = Eigen::Vector4f(0, 0, 0, 1);
      view.cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
    }
    sequence.views.push_back(std::move(view));
  }
  return sequence;
}

std::vector<View> load_view_manifest(const std::filesystem::path& manifest) {
  return load_view_sequence(manifest).views;
}

}  // namespace primgrasp::perception
