#pragma once
/// Perception (docs/design.md section 3): from a cloud to the table and the objects' primitives.
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/scene.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <primgrasp/perception/perception_request.hpp>
#include <string>
#include <vector>

namespace primgrasp::perception {

/// A primitive found in an object, in the cloud (camera) frame.
struct DetectedPrimitive {
  Primitive primitive;
  int inliers = 0;           ///< points that support it (a box: its faces' points)
  std::vector<int> indices;  ///< those points, cloud indices
};

struct DetectedObject {
  std::vector<int> indices;                   ///< its points, cloud indices ascending
  std::vector<DetectedPrimitive> primitives;  ///< most inliers first: [0] is the best
};

/// Wall-clock milliseconds of each stage (for logs and benchmarks; never asserted).
struct StageTimes {
  double table_normals = 0.0;
  double table_plane = 0.0;
  double object_points = 0.0;
  double clusters = 0.0;
  double split = 0.0;  ///< cutting clusters into touching objects
  double object_normals = 0.0;
  double shapes = 0.0;
  double total = 0.0;
};

struct PerceptionResult {
  std::optional<Table> table;  ///< n . x + d = 0, n up (to the camera's side); absent: none
  Eigen::Isometry3d T_camera_table = Eigen::Isometry3d::Identity();  ///< table frame in camera
  std::vector<int> table_indices;       ///< cloud indices of the table's points
  std::vector<DetectedObject> objects;  ///< largest cluster first
  /// Empty when objects were found; otherwise why not ("the cloud has no finite points",
  /// "no plane within 15 deg of up with >= 3 points", "no points above the table", ...).
  std::string reason;
  StageTimes times;
};

/// Runs docs/design.md 3.1-3.6 (and 3.8, boxes) on `cloud`. Throws InputError when the request
/// breaks a rule; a cloud without a table or objects gives an empty result with its reason.
PerceptionResult extract(const Cloud& cloud, const PerceptionRequest& request = {});

/// A perception result as a scene, and which detected object (cluster) each object came from.
struct PerceivedScene {
  /// Camera frame, with the table; an object per detected object with primitives, named
  /// "object_<i>" after its index i in PerceptionResult::objects.
  Scene scene;
  /// Per object of `scene`, its index in PerceptionResult::objects (clusters without
  /// primitives have no object, so the indices can skip).
  std::vector<std::size_t> detected_object;
};

/// The detected objects with primitives as a Scene in the camera frame, with the table.
PerceivedScene to_scene(const PerceptionResult& result);

}  // namespace primgrasp::perception
