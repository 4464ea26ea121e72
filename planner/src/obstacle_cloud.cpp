#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/obstacle_cloud.hpp>
#include <string>

#include "obstacle_cloud_impl.hpp"

namespace primgrasp {

void validate(const ObstacleRequest& request) {
  if (!(request.resolution > 0.0) || !std::isfinite(request.resolution))
    throw InputError("ObstacleRequest.resolution: must be > 0, got " +
                     std::to_string(request.resolution));
  if (!(request.noise_margin >= 0.0) || !std::isfinite(request.noise_margin))
    throw InputError("ObstacleRequest.noise_margin: must be >= 0, got " +
                     std::to_string(request.noise_margin));
}

std::vector<Eigen::Vector3d> unexplained_points(const ObservedPoints& observed, int object_index,
                                                const Object& body,
                                                const ObstacleRequest& request) {
  validate(request);
  if (observed.owner.size() != observed.points.size())
    throw InputError("ObservedPoints.owner: must have one entry per point (" +
                     std::to_string(observed.points.size()) + "), got " +
                     std::to_string(observed.owner.size()));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < observed.points.size(); ++i) {
    const Eigen::Vector3d& p = observed.points[i];
    // Own points near or inside the body are its surface seen with noise; they are what
    // the primitives stand for, and the hand must be free to touch them.
    if (observed.owner[i] == object_index && signed_distance(body, p) <= request.noise_margin)
      continue;
    out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3d> surface_points(const Object& body, double spacing) {
  if (!(spacing > 0.0))
    throw InputError("surface_points: spacing must be > 0, got " + std::to_string(spacing));
  const TriangleMesh mesh = collision_mesh(body);
  std::vector<Eigen::Vector3d> out;
  for (const auto& f : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    // A barycentric grid: neighbours at most longest / n <= spacing apart.
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        out.push_back(a + (static_cast<double>(i) / n) * (b - a) +
                      (static_cast<double>(j) / n) * (c - a));
  }
  return out;
}

namespace {

/// The occupied leaves' centres of `tree` binned in cells of about four voxels, the grid
/// kept under kMaxCells cells (coarser cells for points spread far apart).
VoxelCentres bin_voxel_centres(const octomap::OcTree& tree) {
  constexpr double kMaxCells = 1 << 21;
  VoxelCentres v;
  Eigen::AlignedBox3d bounds;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    v.centres.emplace_back(c.x(), c.y(), c.z());
    v.reach.push_back(0.5 * std::sqrt(3.0) * it.getSize());
    v.max_reach = std::max(v.max_reach, v.reach.back());
    bounds.extend(v.centres.back());
  }
  if (v.centres.empty()) return v;
  v.cell = 4.0 * tree.getResolution();
  const Eigen::Vector3d extent = bounds.sizes();
  auto cells = [&] { return ((extent / v.cell).array().floor() + 1.0).prod(); };
  while (cells() > kMaxCells) v.cell *= 2.0;
  v.origin = bounds.min();
  v.dims = ((extent / v.cell).array().floor() + 1.0).cast<int>();
  auto cell_of = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i c = ((p - v.origin) / v.cell).array().floor().cast<int>();
    const Eigen::Vector3i k = c.cwiseMax(0).cwiseMin(v.dims - Eigen::Vector3i::Ones());
    return (k.z() * v.dims.y() + k.y()) * v.dims.x() + k.x();
  };
  // Counting sort of the centres by cell.
  v.start.assign(static_cast<std::size_t>(v.dims.prod()) + 1, 0);
  for (const Eigen::Vector3d& c : v.centres) ++v.start[static_cast<std::size_t>(cell_of(c)) + 1];
  for (std::size_t i = 1; i < v.start.size(); ++i) v.start[i] += v.start[i - 1];
  std::vector<int> next(v.start.begin(), v.start.end() - 1);
  std::vector<Eigen::Vector3d> centres(v.centres.size());
  std::vector<double> reach(v.reach.size());
  for (std::size_t i = 0; i < v.centres.size(); ++i) {
    const int slot = next[static_cast<std::size_t>(cell_of(v.centres[i]))]++;
    centres[static_cast<std::size_t>(slot)] = v.centres[i];
    reach[static_cast<std::size_t>(slot)] = v.reach[i];
  }
  v.centres = std::move(centres);
  v.reach = std::move(reach);
  return v;
}

/// Distance from a point (shape frame) to a link shape, 0 inside.
double point_shape_distance(const LinkShape& s, const Eigen::Vector3d& p) {
  switch (s.type) {
    case LinkShape::Type::Box:
      return (p.cwiseAbs() - 0.5 * s.box_size).cwiseMax(0.0).norm();
    case LinkShape::Type::Sphere:
      return std::max(0.0, p.norm() - s.radius);
    case LinkShape::Type::Capsule: {
      const double z = std::clamp(p.z(), -0.5 * s.length, 0.5 * s.length);
      return std::max(0.0, (p - Eigen::Vector3d(0, 0, z)).norm() - s.radius);
    }
    case LinkShape::Type::Cylinder: {
      // sqrt, not std::hypot: hypot's care for overflow cost a fifth of the queries' time, and
      // these are lengths of metres.
      const double radial = std::max(0.0, std::sqrt(p.x() * p.x() + p.y() * p.y()) - s.radius);
      const double axial = std::max(0.0, std::abs(p.z()) - 0.5 * s.length);
      return std::sqrt(radial * radial + axial * axial);
    }
  }
  return 0.0;
}

/// Half extents of the box around a link shape (shape frame).
Eigen::Vector3d shape_half_extents(const LinkShape& s) {
  switch (s.type) {
    case LinkShape::Type::Box:
      return 0.5 * s.box_size;
    case LinkShape::Type::Sphere:
      return Eigen::Vector3d::Constant(s.radius);
    case LinkShape::Type::Capsule:
      return Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length + s.radius);
    case LinkShape::Type::Cylinder:
      return Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length);
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

double VoxelCentres::distance(const LinkShape& shape, const Eigen::Isometry3d& T_object_shape,
                              double cutoff) const {
  if (centres.empty()) return cutoff;
  // Only centres within cutoff + reach of the shape's box can answer below the cutoff.
  const Eigen::Vector3d half = T_object_shape.linear().cwiseAbs() * shape_half_extents(shape) +
                               Eigen::Vector3d::Constant(std::min(cutoff, 1e3) + max_reach);
  const Eigen::Vector3d lo = T_object_shape.translation() - half - origin;
  const Eigen::Vector3d hi = T_object_shape.translation() + half - origin;
  const Eigen::Vector3i c0 = (lo / cell).array().floor().cast<int>().max(0).matrix();
  const Eigen::Vector3i c1 = (hi / cell)
                                 .array()
                                 .floor()
                                 .cast<int>()
                                 .min((dims - Eigen::Vector3i::Ones()).array())
                                 .matrix();
  if ((c0.array() > c1.array()).any()) return cutoff;
  const Eigen::Isometry3d T_shape_object = T_object_shape.inverse();
  // A cell's centres lie within half its diagonal of its middle and the distance to the shape
  // is 1-Lipschitz, so a cell whose middle is that much (and max_reach) farther than the best so
  // far cannot improve it: one evaluation per cell instead of one per centre for most of the
  // box, which the cutoff of a far link makes large. The minimum is the same.
  const double cell_reach = 0.5 * std::sqrt(3.0) * cell + max_reach;
  double best = cutoff;
  for (int z = c0.z(); z <= c1.z(); ++z)
    for (int y = c0.y(); y <= c1.y(); ++y) {
      const int row = (z * dims.y() + y) * dims.x();
      for (int x = c0.x(); x <= c1.x(); ++x) {
        const int first = start[static_cast<std::size_t>(row + x)];
        const int last = start[static_cast<std::size_t>(row + x + 1)];
        if (first == last) continue;
        const Eigen::Vector3d middle =
            origin + cell * (Eigen::Vector3d(x, y, z).array() + 0.5).matrix();
        if (point_shape_distance(shape, T_shape_object * middle) - cell_reach > best) continue;
        for (int i = first; i < last; ++i) {
          const std::size_t k = static_cast<std::size_t>(i);
          const double d = point_shape_distance(shape, T_shape_object * centres[k]) - reach[k];
          best = std::min(best, std::max(0.0, d));
        }
      }
    }
  return best;
}

ObstacleCloud::ObstacleCloud(const std::vector<Eigen::Vector3d>& points, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw InputError("ObstacleCloud: resolution must be > 0, got " + std::to_string(resolution));
  auto impl = std::make_shared<Impl>();
  impl->resolution = resolution;
  if (!points.empty()) {
    auto tree = std::make_shared<octomap::OcTree>(resolution);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d& p = points[i];
      if (!p.allFinite())
        throw InputError("ObstacleCloud: point " + std::to_string(i) + " is not finite");
      tree->updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                        static_cast<float>(p.z())),
                       true);
    }
    tree->updateInnerOccupancy();
    impl->occupied = tree->getNumLeafNodes();
    impl->voxels = bin_voxel_centres(*tree);
    impl->tree = std::make_shared<const fcl::OcTreed>(
        std::shared_ptr<const octomap::OcTree>(std::move(tree)));
  }
  impl_ = std::move(impl);
}

bool ObstacleCloud::empty() const { return impl_->tree == nullptr; }
std::size_t ObstacleCloud::occupied_voxels() const { return impl_->occupied; }
double ObstacleCloud::resolution() const { return impl_->resolution; }

}  // namespace primgrasp
