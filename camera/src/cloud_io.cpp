#include <pcl/io/pcd_io.h>

#include <primgrasp/camera/cloud_io.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/temporary_file.hpp>
#include <system_error>

namespace primgrasp {

void save_cloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::filesystem::path& file,
                PcdEncoding encoding) {
  namespace fs = std::filesystem;
  // A temporary name in the same folder, so the rename is atomic and no half-written PCD
  // is ever seen under the real name.
  const fs::path temp = temporary_beside(file);
  int status = -1;
  try {
    status = encoding == PcdEncoding::Binary
                 ? pcl::io::savePCDFileBinary(temp.string(), cloud)
                 : pcl::io::savePCDFileBinaryCompressed(temp.string(), cloud);
  } catch (const std::exception& e) {
    status = -1;
  }
  if (status != 0) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError(file.string() +
                     ": cannot write the point cloud (is the folder there and "
                     "writable?)");
  }
  std::error_code error;
  fs::rename(temp, file, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError(file.string() + ": cannot write the point cloud: " + error.message());
  }
}

pcl::PointCloud<pcl::PointXYZ> load_cloud(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw InputError(file.string() + ": no such file");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  int status = -1;
  try {
    status = pcl::io::loadPCDFile(file.string(), cloud);
  } catch (const std::exception& e) {
    status = -1;
  }
  if (status != 0) throw InputError(file.string() + ": not a readable PCD file");
  return cloud;
}

}  // namespace primgrasp
