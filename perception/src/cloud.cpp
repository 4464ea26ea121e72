#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/perception/cloud.hpp>
#include <string>

namespace primgrasp::perception {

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
  for (const char* axis : {"x", "y", "z"}) {
    const bool present = std::any_of(blob.fields.begin(), blob.fields.end(),
                                     [&](const pcl::PCLPointField& f) { return f.name == axis; });
    if (!present) {
      throw InputError(name + ": field '" + axis + "' missing: a cloud needs x, y and z");
    }
  }
  Cloud cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  cloud.sensor_origin_ = origin;
  cloud.sensor_orientation_ = orientation;
  return cloud;
}

}  // namespace primgrasp::perception
