#pragma once
/// The virtual depth camera: ray casts (Bullet) from a pinhole camera into a scene of objects
/// and a finite table top, giving an organized point cloud as a real RGB-D sensor would.
// clang-format off
// First: object.hpp (via scene.hpp) uses TessellationRequest without including its header.
#include <primgrasp/objects/tessellate.hpp>
// clang-format on
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <primgrasp/camera/camera_intrinsics.hpp>
#include <primgrasp/camera/depth_noise.hpp>
#include <primgrasp/objects/scene.hpp>
#include <vector>

namespace primgrasp {

/// The frame of the rendered points.
enum class CloudFrame {
  Camera,  ///< as a sensor gives them: camera frame, VIEWPOINT identity
  Scene,   ///< in the scene's frame; VIEWPOINT (sensor origin/orientation) = camera pose
};

/// The finite table top that stands for the scene's table plane: a thin box whose top face
/// lies in the plane. Its centre is `center` projected on the plane, or when absent the centre
/// of the objects' bounding box projected on the plane (the plane's point nearest the scene
/// origin when there are no objects). Its edges run along the scene x axis projected on the
/// plane (`length`) and the plane normal x that (`width`); scene y projected when x is
/// parallel to the normal.
struct TableTopRequest {
  double length = 1.2;                    ///< m, > 0, along the projected scene x axis
  double width = 1.0;                     ///< m, > 0
  double thickness = 0.03;                ///< m, > 0, below the plane
  std::optional<Eigen::Vector3d> center;  ///< scene frame; default: objects' centre
};

/// Options of one render. Lengths in metres.
struct RenderRequest {
  CameraIntrinsics intrinsics;
  /// Camera frame (+z forward, +x right, +y down, as a real sensor and PCL) in the scene
  /// frame; see look_at(). Its rotation must be orthonormal (within 1e-6).
  Eigen::Isometry3d T_scene_camera = Eigen::Isometry3d::Identity();
  double min_depth = 0.3;  ///< m, >= 0: nearer surfaces give no point (NaN)
  double max_depth = 5.0;  ///< m, > min_depth: farther surfaces give no point (NaN)
  CloudFrame frame = CloudFrame::Camera;
  bool noise = true;  ///< add the depth noise of `noise_model`
  DepthNoiseModel noise_model;
  /// Seeds the noise. Each image row draws from its own std::mt19937_64 seeded from
  /// (seed, row), so the cloud is the same at any thread count.
  std::uint64_t seed = 1;
  TableTopRequest table;  ///< used when the scene has a table
  /// Resolution of the objects' triangle meshes that Bullet's BVH searches. The hit on a
  /// primitive body is then refined onto the analytic surface (signed distance, double
  /// precision), so the mesh resolution does not limit the accuracy.
  TessellationRequest tessellation;
  int threads = 0;  ///< 0: all cores (TBB's default); else at most this many
};

/// Ground-truth labels per pixel (RenderedCloud::hit_object).
inline constexpr int kHitTable = -1;  ///< the table top
inline constexpr int kHitNone = -2;   ///< nothing within the depth range (the point is NaN)

struct RenderedCloud {
  /// Organized: width x height of the intrinsics, row-major (cloud.at(u, v)), NaN where no
  /// surface was seen, is_dense = false. sensor_origin_ / sensor_orientation_ hold the camera
  /// pose in the cloud's frame (identity for CloudFrame::Camera).
  pcl::PointCloud<pcl::PointXYZ> cloud;
  /// Per pixel (same order as the cloud): the index into Scene::objects of the object hit,
  /// kHitTable or kHitNone.
  std::vector<int> hit_object;
  /// Per pixel: the noise-free depth z of the surface hit (m; NaN where nothing was hit).
  std::vector<float> true_depth;
  Eigen::Isometry3d T_scene_camera = Eigen::Isometry3d::Identity();  ///< as requested
  CloudFrame frame = CloudFrame::Camera;
};

/// The centre of the bounding box of the objects' bodies (scene frame): where the table top
/// is centred and what `primgrasp render` looks at by default; nullopt without objects.
std::optional<Eigen::Vector3d> objects_center(const Scene& scene,
                                              const TessellationRequest& tessellation = {});

/// Renders the scene. Throws InputError on bad intrinsics, depth range, noise model, table
/// size or pose, and when the camera is inside an object ("camera position [..] is inside
/// object 0 'bottle'").
RenderedCloud render(const Scene& scene, const RenderRequest& request);

}  // namespace primgrasp
