#pragma once
/// The input of perception: a point cloud in the camera frame (metres), organized (width x
/// height, NaN for invalid pixels) or not. The sensor origin is the viewpoint that normals are
/// oriented to.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>

namespace primgrasp::perception {

using CloudPoint = pcl::PointXYZ;
using Cloud = pcl::PointCloud<CloudPoint>;

/// Largest |coordinate| of a finite point load_cloud() accepts, in the file's units (100 km in
/// metres, 100 m in millimetres): beyond it PCL's voxel grid and FLANN's kd-tree overflow.
inline constexpr float kMaxCloudCoordinate = 1e5f;

/// Reads a PCD or PLY file (by extension, case-insensitive) through pcl::PCLPointCloud2, so any
/// field layout with x, y and z works (extra fields such as rgba, label or normals are ignored).
/// The PCD VIEWPOINT becomes cloud.sensor_origin_ / sensor_orientation_; the organized layout
/// (width x height) is kept; x, y, z may be float32 or float64. Throws InputError "<file>:
/// <problem>" when the file cannot be read, has another extension, a PCD header that does not
/// match its data (more than 50 million points among the rest), no x, y or z field (or one
/// that is not a float), or a point beyond kMaxCloudCoordinate.
Cloud load_cloud(const std::filesystem::path& file);

}  // namespace primgrasp::perception
