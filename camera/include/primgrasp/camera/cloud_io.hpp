#pragma once
/// PCD files of rendered clouds (PCL's writer and reader), VIEWPOINT included.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>

namespace primgrasp {

enum class PcdEncoding {
  Binary,            ///< PCL's "binary": fastest to read, 12 bytes per point (3.7 MB at VGA)
  BinaryCompressed,  ///< PCL's "binary_compressed" (LZF): much smaller for clouds with NaNs
};

/// Writes the cloud (organized or not) with its sensor origin/orientation as the VIEWPOINT,
/// through a temporary file in the same folder renamed into place. Throws InputError
/// "<file>: cannot write ..." on failure.
void save_cloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::filesystem::path& file,
                PcdEncoding encoding = PcdEncoding::Binary);

/// Reads a PCD file (x, y, z fields). Throws InputError "<file>: ..." when it is missing or
/// unreadable.
pcl::PointCloud<pcl::PointXYZ> load_cloud(const std::filesystem::path& file);

}  // namespace primgrasp
