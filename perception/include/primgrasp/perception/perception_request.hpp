#pragma once
/// Options of extract(): every parameter with its default and unit (metres, radians).
#include <Eigen/Core>
#include <optional>
#include <string>

namespace primgrasp::perception {

struct PerceptionRequest {
  // --- normals (docs/design.md 3.1)
  int normal_neighbours = 25;  ///< k of the k-nearest-neighbour PCA normals, >= 3
  /// Point the normals are oriented to (camera frame, m); absent: the cloud's sensor origin
  /// (the PCD VIEWPOINT, else the origin).
  std::optional<Eigen::Vector3d> viewpoint;

  // --- table plane (3.2)
  /// Gravity "up" in the camera frame (any length > 0); absent: the largest plane seen from
  /// its front side is the table.
  std::optional<Eigen::Vector3d> up;
  double plane_angle = 15.0 * 3.14159265358979323846 / 180.0;  ///< rad, table normal vs up
  double plane_distance = 0.015;     ///< m, a point is on the table when closer than this
  double plane_normal_angle = 0.35;  ///< rad (20 deg), point normal vs table normal for inliers
  int plane_iterations = 200;        ///< RANSAC samples for the table
  int plane_sample_points = 6000;    ///< the table is searched on about this many points (stride)
  /// The table must hold at least this fraction of the finite points (a cloud without a
  /// dominant plane has no table).
  double plane_min_fraction = 0.1;

  // --- object points (3.3)
  double prism_min_height = 0.01;  ///< m above the table where object points start
  double prism_max_height = 0.5;   ///< m above the table where they end

  // --- clusters (3.4)
  double cluster_tolerance = 0.01;  ///< m, Euclidean flood-fill radius
  int min_cluster_size = 50;        ///< points; smaller clusters are dropped
  int max_cluster_size = 1000000;   ///< points; larger clusters are dropped
  /// m; a cluster whose lowest point is higher above the table floats (stereo artefacts,
  /// something held over the table) and is dropped. Generous: the lowest *visible* point of a
  /// large ball is several centimetres up. <= 0 keeps every cluster.
  double max_float_height = 0.06;

  // --- touching objects: each cluster cut at concave edges (supervoxels + LCCP)
  bool split_touching = true;       ///< false: one object per cluster (the thesis)
  double split_voxel = 0.0075;      ///< m, supervoxel leaf (PCL's LCCP example)
  double split_seed = 0.03;         ///< m, supervoxel seed spacing (PCL's LCCP example)
  double split_concavity = 0.1745;  ///< rad (10 deg); a concave edge flatter than this joins
  /// A piece of a cluster is its own object when it holds at least this fraction of the
  /// cluster and min_cluster_size points; smaller pieces join the nearest large piece.
  double split_min_fraction = 0.1;

  // --- shapes (3.5, thesis Algorithm 4.1)
  double inlier_distance = 0.004;  ///< m, a point supports a shape when its distance is below this
  double alpha = 0.35;             ///< rad (20 deg), ... and its normal deviates less than this
  double th1 = 0.3;                ///< stop when fewer than th1 * |cluster| points remain
  double th2 = 0.1;                ///< accept a shape when its support exceeds th2 * |cluster|
  int iterations = 300;            ///< minimal-set samples per shape type per extraction round
  int score_sample = 800;  ///< candidates are ranked on this many random points, then counted
  /// A more complex shape (plane < sphere < cylinder < cone) replaces a simpler one only when
  /// its support is larger by this fraction (0.1 = 10 %).
  double complexity_margin = 0.1;
  double min_cone_half_angle = 0.09;  ///< rad (5 deg); a narrower cone is a cylinder
  double max_cone_half_angle = 1.40;  ///< rad (80 deg); a wider cone is a plane
  /// Largest sphere/cylinder radius as a multiple of the cluster's bounding-box diagonal
  /// (a plane before a huge sphere).
  double max_radius_ratio = 1.0;
  bool detect_planes = true;  ///< shape types searched
  bool detect_spheres = true;
  bool detect_cylinders = true;
  bool detect_cones = true;
  bool refine = true;          ///< least-squares refinement of accepted shapes
  int refine_iterations = 30;  ///< Levenberg-Marquardt iterations
  bool fit_boxes = true;       ///< two or three perpendicular planes of a cluster -> a box
  double box_angle = 0.17;     ///< rad (10 deg), tolerance on perpendicularity
  /// Shapes standing on the table (axis within plane_angle of the table normal, lower end
  /// within prism_min_height + 2 inlier_distance of it) are extended down to the table.
  bool extend_to_table = true;

  // --- execution
  unsigned long long seed = 1;  ///< RANSAC seed; same input + seed -> same output
  int threads = 0;              ///< worker threads, 0 = all hardware threads
};

/// Sets one field from "name=value" (the names above; angles in radians, booleans
/// true/false/1/0, vectors "x,y,z"). Throws InputError "--param <text>: <problem>" for an
/// unknown name, a malformed value or one that breaks the field's rule.
void set_param(PerceptionRequest& request, const std::string& name_equals_value);

/// Throws InputError naming the first field that breaks its rule (e.g. "inlier_distance: must be
/// positive, got -1").
void validate(const PerceptionRequest& request);

}  // namespace primgrasp::perception
