// The cap of a cylinder that an object standing on it hides in part (a tin stacked on a tin):
// the seen crescent of the lid joins the can; a face reaching beyond the can or a strip does not.
#include "cylinder_caps.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace primgrasp::perception {
namespace {

constexpr double kAngle = 0.35;  // rad, the default alpha
constexpr double kGap = 0.013;   // m, 2 inlier distances + 5 mm as perception passes

struct Lid {
  Cylinder can;
  PlanePatch patch;
  std::vector<Eigen::Vector3d> points;
};

// A standing can of radius r and its lid's points outside the footprint of a smaller can of
// radius `upper` standing on it at `offset` from the axis (along x), with the patch spanning
// them in the lid's frame as perception sizes it (centre: midpoint of the extents).
Lid hidden_lid(double r, double upper, double offset, std::mt19937_64& rng) {
  Lid lid;
  lid.can.center = Eigen::Vector3d(0.3, -0.1, 0.05);
  lid.can.axis = Eigen::Vector3d::UnitZ();
  lid.can.radius = r;
  lid.can.height = 0.1;
  const double top = lid.can.center.z() + 0.05;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
  while (lid.points.size() < 2000) {
    const Eigen::Vector2d q(r * unit(rng), r * unit(rng));
    if (q.norm() > r || (q - Eigen::Vector2d(offset, 0.0)).norm() < upper) continue;
    lid.points.push_back(lid.can.center + Eigen::Vector3d(q.x(), q.y(), 0.05 + 0.001 * unit(rng)));
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  lid.patch.normal = Eigen::Vector3d::UnitZ();
  lid.patch.x_axis = Eigen::Vector3d::UnitY();
  const Eigen::Vector2d middle = 0.5 * (low + high);
  lid.patch.center = lid.can.center + Eigen::Vector3d(middle.x(), middle.y(), 0.0);
  lid.patch.center.z() = top;
  lid.patch.width = high.y() - low.y();
  lid.patch.height = high.x() - low.x();
  return lid;
}

TEST(CylinderCaps, LidHalfHiddenByAStackedCanIsAHiddenCapButNotAWholeCap) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> radius(0.03, 0.1), share(0.7, 0.95), shift(0.1, 0.5);
  for (int sample = 0; sample < 50; ++sample) {
    const double r = radius(rng);
    const double upper = share(rng) * r;
    const Lid lid = hidden_lid(r, upper, shift(rng) * r, rng);
    EXPECT_TRUE(is_hidden_cylinder_cap(lid.can, lid.patch, lid.points, kAngle, kGap))
        << "sample " << sample << ": r " << r << ", the crescent " << lid.patch.width << " x "
        << lid.patch.height;
    // The rule for a whole lid refuses the crescent: it is too narrow one way.
    if (std::min(lid.patch.width, lid.patch.height) < 0.7 * 2.0 * r) {
      EXPECT_FALSE(is_cylinder_cap(lid.can, lid.patch, kAngle, kGap)) << "sample " << sample;
    }
  }
}

TEST(CylinderCaps, FaceReachingBeyondTheCanIsNoHiddenCap) {
  std::mt19937_64 rng(18);
  Lid lid = hidden_lid(0.05, 0.04, 0.02, rng);
  // A box top the can stands beside: a tenth of the face's points lie 3 cm out of the disc.
  for (std::size_t i = 0; i < lid.points.size(); i += 10) lid.points[i].x() += 0.08;
  EXPECT_FALSE(is_hidden_cylinder_cap(lid.can, lid.patch, lid.points, kAngle, kGap));
}

TEST(CylinderCaps, StripNarrowerThanTheCanOrAwayFromItsEndsIsNoHiddenCap) {
  std::mt19937_64 rng(19);
  Lid lid = hidden_lid(0.05, 0.04, 0.02, rng);
  ASSERT_TRUE(is_hidden_cylinder_cap(lid.can, lid.patch, lid.points, kAngle, kGap));
  Lid strip = lid;
  strip.patch.width = strip.patch.height = 0.5 * 2.0 * lid.can.radius;
  EXPECT_FALSE(is_hidden_cylinder_cap(strip.can, strip.patch, strip.points, kAngle, kGap));
  Lid middle = lid;
  middle.patch.center.z() -= 0.04;  // a ledge at mid-height, not the end
  EXPECT_FALSE(is_hidden_cylinder_cap(middle.can, middle.patch, middle.points, kAngle, kGap));
  Lid tilted = lid;
  tilted.patch.normal = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * lid.patch.normal;
  EXPECT_FALSE(is_hidden_cylinder_cap(tilted.can, tilted.patch, tilted.points, kAngle, kGap));
}

}  // namespace
}  // namespace primgrasp::perception
