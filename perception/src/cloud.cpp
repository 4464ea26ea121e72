#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <string>

#include "pcd_header.hpp"

namespace primgrasp::perception {

namespace {

/// A PLY cloud's header must end within its first 64 KiB (PCL's PLY reader, like assimp's,
/// trusts it).
void check_ply_cloud_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.rfind("ply", 0) != 0)
    throw InputError(file.string() + ": cannot read: not a valid ply file (no ply header)");
  if (head.find("end_header") == std::string::npos)
    throw InputError(file.string() + ": PLY header without end_header in its first 64 KiB");
}

/// The x, y, z of every point: float32 fields through PCL, float64 ones converted here (PCL's
/// fromPCLPointCloud2 matches float32 only and would drop them silently).
Cloud points_of(const pcl::PCLPointCloud2& blob, const std::string& name) {
  const pcl::PCLPointField* axes[3] = {nullptr, nullptr, nullptr};
  const char* const names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    for (const pcl::PCLPointField& f : blob.fields)
      if (f.name == names[a]) axes[a] = &f;
    if (!axes[a])
      throw InputError(name + ": field '" + names[a] + "' missing: a cloud needs x, y and z");
    if (axes[a]->datatype != pcl::PCLPointField::FLOAT32 &&
        axes[a]->datatype != pcl::PCLPointField::FLOAT64)
      throw InputError(name + ": field '" + names[a] +
                       "' must be a float32 or float64 number (TYPE F, SIZE 4 or 8)");
  }
  Cloud cloud;
  if (std::all_of(std::begin(axes), std::end(axes), [](const pcl::PCLPointField* f) {
        return f->datatype == pcl::PCLPointField::FLOAT32;
      })) {
    pcl::fromPCLPointCloud2(blob, cloud);
    return cloud;
  }
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.is_dense = blob.is_dense;
  cloud.resize(static_cast<std::size_t>(blob.width) * blob.height);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    float* xyz[3] = {&cloud[i].x, &cloud[i].y, &cloud[i].z};
    for (int a = 0; a < 3; ++a) {
      if (axes[a]->datatype == pcl::PCLPointField::FLOAT32) {
        std::memcpy(xyz[a], point + axes[a]->offset, sizeof(float));
      } else {
        double v;
        std::memcpy(&v, point + axes[a]->offset, sizeof v);
        *xyz[a] = static_cast<float>(v);
      }
    }
  }
  return cloud;
}

void check_coordinates(const Cloud& cloud, const std::string& name) {
  for (const CloudPoint& p : cloud.points) {
    for (const float v : {p.x, p.y, p.z}) {
      if (std::isfinite(v) && std::abs(v) > kMaxCloudCoordinate)
        throw InputError(name + ": a point coordinate of " + std::to_string(v) +
                         " is beyond the limit of 100000 (file units) from the camera");
    }
  }
}

}  // namespace

Cloud load_cloud(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".pcd" && extension != ".ply") {
    throw InputError(name + ": not a point cloud: the extension must be .pcd or .ply, got '" +
                     extension + "'");
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(name + ": cannot read: no such file");
  }
  // PCL's readers trust the header; a header that lies can crash them.
  if (extension == ".pcd")
    detail::check_pcd_header(file);
  else
    check_ply_cloud_header(file);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int status = -1;
  if (extension == ".pcd") {
    pcl::PCDReader reader;
    int version = 0;
    status = reader.read(name, blob, origin, orientation, version);
  } else {
    pcl::PLYReader reader;
    int version = 0;
    status = reader.read(name, blob, origin, orientation, version);
  }
  if (status < 0)
    throw InputError(name + ": cannot read: not a valid " + extension.substr(1) + " file");
  Cloud cloud = points_of(blob, name);
  check_coordinates(cloud, name);
  cloud.sensor_origin_ = origin;
  cloud.sensor_orientation_ = orientation;
  return cloud;
}

}  // namespace primgrasp::perception
