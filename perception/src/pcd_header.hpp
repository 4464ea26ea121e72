#pragma once
// A PCD file's header, checked before PCL reads it: PCL's reader trusts the header, and one
// that lies (COUNT -1, POINTS -5, no DATA, a binary_compressed block of size 0, fewer bytes
// than the points need) crashes it or fromPCLPointCloud2.
#include <filesystem>

namespace primgrasp::perception::detail {

/// Most points a cloud file may hold (a 4K depth image is 8.3 million).
inline constexpr double kMaxCloudPoints = 50e6;

/// Throws InputError "<file>: PCD header: <problem>" unless the header is complete and
/// consistent (FIELDS, SIZE, TYPE and COUNT of one length, sizes 1/2/4/8, types I/U/F, counts
/// and WIDTH/HEIGHT positive, POINTS = WIDTH * HEIGHT within kMaxCloudPoints) and the data after
/// it is as long as the points need (binary: POINTS * point size; binary_compressed: the
/// block sizes it states; ascii: a line per point, of as many values as the fields count).
void check_pcd_header(const std::filesystem::path& file);

}  // namespace primgrasp::perception::detail
