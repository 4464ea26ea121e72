// White-box property tests of the supported-shape rules (perception/src/supported_shapes.hpp):
// how far a primitive reaches under the table, and the box of points standing on it.
#include "supported_shapes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <primgrasp/objects/object.hpp>
#include <random>

namespace primgrasp::perception {
namespace {

using Eigen::Vector3d;

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Primitive random_primitive(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vector3d center(u(rng) - 0.5, u(rng) - 0.5, 0.2 * u(rng) - 0.05);
  switch (static_cast<int>(4.0 * u(rng))) {
    case 0:
      return Sphere{center, 0.01 + 0.1 * u(rng)};
    case 1:
      return Cylinder{center, random_unit(rng), 0.01 + 0.05 * u(rng), 0.02 + 0.2 * u(rng)};
    case 2: {
      Cone cone;
      cone.apex = center;
      cone.axis = random_unit(rng);
      cone.half_angle = 0.1 + 1.0 * u(rng);
      cone.offset = 0.05 * u(rng);
      cone.height = 0.02 + 0.1 * u(rng);
      return cone;
    }
    default: {
      Box box;
      box.center = center;
      box.size = Vector3d(0.02 + 0.2 * u(rng), 0.02 + 0.2 * u(rng), 0.02 + 0.2 * u(rng));
      box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * u(rng), random_unit(rng)));
      return box;
    }
  }
}

// The objects module's tessellation is the reference: its lowest vertex is the body's lowest
// point, within the chord error of the round shapes.
TEST(SupportedShapes, DepthBelowTableIsTheLowestPointOfTheTessellatedBody) {
  std::mt19937_64 rng(17);
  Table table;  // z = 0, normal +z
  table.normal = Vector3d::UnitZ();
  table.offset = 0.0;
  for (int sample = 0; sample < 300; ++sample) {
    const Primitive primitive = random_primitive(rng);
    Object body;
    body.primitives = {primitive};
    const double lowest = bounds(collision_mesh(body)).min().z();
    // The collision mesh's round shapes are polygons close to the surface (within a fraction of
    // a millimetre at these sizes, either side): well inside 2.5 mm.
    EXPECT_NEAR(depth_below_table(primitive, table), -lowest, 2.5e-3)
        << "sample " << sample << ": " << type_name(primitive);
  }
}

TEST(SupportedShapes, StandingBoxOfABoxsSurfacePointsIsThatBoxDownToTheTable) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Table table;
  table.normal = Vector3d::UnitZ();
  table.offset = 0.0;
  for (int sample = 0; sample < 50; ++sample) {
    const Vector3d size(0.03 + 0.2 * u(rng), 0.03 + 0.2 * u(rng), 0.03 + 0.2 * u(rng));
    const double yaw = M_PI * u(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
    const Vector3d center(u(rng) - 0.5, u(rng) - 0.5, 0.5 * size.z());
    // The top and two sides a camera sees, sampled densely, but only from 5 mm up: the bottom
    // rows are hidden below the prism's start.
    std::vector<Vector3d> points;
    for (int i = 0; i < 3000; ++i) {
      Vector3d local(size.x() * (u(rng) - 0.5), size.y() * (u(rng) - 0.5),
                     size.z() * (u(rng) - 0.5));
      const int face = i % 3;
      if (face == 0) local.z() = 0.5 * size.z();
      if (face == 1) local.x() = 0.5 * size.x();
      if (face == 2) local.y() = 0.5 * size.y();
      const Vector3d p = center + R * local;
      if (p.z() > 0.005) points.push_back(p);
    }
    const auto box = standing_box(points, table, R.col(0), std::nullopt, false, 0.02);
    ASSERT_TRUE(box.has_value()) << "sample " << sample;
    const Eigen::Matrix3d axes = box->orientation.toRotationMatrix();
    // Its first axis is the box's x (either sign); the percentiles trim at most 1 % a side.
    EXPECT_GT(std::abs(axes.col(0).dot(R.col(0))), 1.0 - 1e-9) << "sample " << sample;
    EXPECT_NEAR(box->size.x(), size.x(), 0.02 * size.x()) << "sample " << sample;
    EXPECT_NEAR(box->size.y(), size.y(), 0.02 * size.y()) << "sample " << sample;
    EXPECT_NEAR(box->size.z(), size.z(), 0.01 * size.z() + 1e-9) << "sample " << sample;
    EXPECT_NEAR(box->center.z() - 0.5 * box->size.z(), 0.0, 1e-9) << "sample " << sample;
  }
}

TEST(SupportedShapes, ASlantedFaceIsTheFrontOfTheBoxBehindIt) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.45, Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Vector3d size(0.2, 0.15, 0.06), center(0.1, -0.2, 0.3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Vector3d> points;
  for (int i = 0; i < 4000; ++i)
    points.push_back(center + R * size.cwiseProduct(Vector3d(u(rng), u(rng), u(rng))));
  PlanePatch face;  // the box's +z face
  face.normal = R.col(2);
  face.x_axis = R.col(0);
  face.center = center + 0.5 * size.z() * R.col(2);
  face.width = size.x();
  face.height = size.y();
  Table table;
  table.normal = Vector3d::UnitZ();
  table.offset = 0.0;
  // 0.45 rad about a horizontal axis: neither a top face nor a side face within 15 deg.
  const auto box = box_of_face(face, points, table, 0.26, 0.02);
  ASSERT_TRUE(box.has_value());
  EXPECT_NEAR(box->size.x(), size.x(), 0.02 * size.x());
  EXPECT_NEAR(box->size.y(), size.y(), 0.02 * size.y());
  EXPECT_NEAR(box->size.z(), size.z(), 0.02 * size.z());
  EXPECT_LT((box->center - center).norm(), 0.002);
  EXPECT_GT(std::abs((box->orientation * Vector3d::UnitZ()).dot(R.col(2))), 1.0 - 1e-9);
}

// A box standing on a tilted table (any yaw), and low points scattered around and inside it:
// the widened box holds the box and the points' extent across the table, keeps its height and
// bottom, and is the box itself when the points lie within it.
TEST(SupportedShapes, WidenedOverLowPointsHoldsTheBoxAndThePointsAndKeepsItsHeight) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int sample = 0; sample < 200; ++sample) {
    Table table;
    table.normal = (Vector3d::UnitZ() + 0.3 * random_unit(rng)).normalized();
    table.offset = 0.2 * u(rng) - 0.1;
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(6.28 * u(rng), table.normal));
    const Eigen::Quaterniond up_to_normal =
        Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), table.normal);
    Box box;
    box.orientation = yaw * up_to_normal;
    box.size = Vector3d(0.02 + 0.1 * u(rng), 0.02 + 0.1 * u(rng), 0.01 + 0.1 * u(rng));
    const Vector3d on_table = -table.offset * table.normal;
    box.center = on_table + box.orientation * Vector3d(0.2 * u(rng) - 0.1, 0.2 * u(rng) - 0.1,
                                                       0.5 * box.size.z());
    const bool inside = sample % 4 == 0;
    const double reach = inside ? 0.5 : 0.5 + 0.5 * u(rng);
    std::vector<Vector3d> low;
    for (int k = 0; k < 50; ++k) {
      const Vector3d local((2.0 * u(rng) - 1.0) * reach * box.size.x(),
                           (2.0 * u(rng) - 1.0) * reach * box.size.y(), 0.004 * u(rng));
      low.push_back(box.center + box.orientation * (local - Vector3d(0, 0, 0.5 * box.size.z())));
    }
    const Box widened = widened_over_low_points(box, low, table, 0.26, 0.02);
    const Eigen::Matrix3d R = box.orientation.toRotationMatrix();
    const Vector3d center = R.transpose() * widened.center, old_center = R.transpose() * box.center;
    EXPECT_NEAR(widened.size.z(), box.size.z(), 1e-9) << sample;
    EXPECT_NEAR(center.z() - 0.5 * widened.size.z(), old_center.z() - 0.5 * box.size.z(), 1e-9);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(center(k) - 0.5 * widened.size(k), old_center(k) - 0.5 * box.size(k) + 1e-9);
      EXPECT_GE(center(k) + 0.5 * widened.size(k), old_center(k) + 0.5 * box.size(k) - 1e-9);
    }
    if (inside) {  // the box itself, bit for bit (the trial's other boxes do not change)
      EXPECT_EQ(widened.center, box.center) << sample;
      EXPECT_EQ(widened.size, box.size) << sample;
      EXPECT_EQ(widened.orientation.coeffs(), box.orientation.coeffs()) << sample;
      continue;
    }
    // All points lie inside, or within the 3 mm a side must be overhung to move, but the
    // robust extent's trimmed 0.5 % per side: the 99.5 % percentile of 50 points is the
    // second largest, so at most one point per side is out.
    for (int k = 0; k < 2; ++k) {
      int below = 0, beyond = 0;
      for (const Vector3d& p : low) {
        const double q = (widened.orientation.conjugate() * (p - widened.center))(k);
        below += q < -0.5 * widened.size(k) - 0.003 - 1e-9;
        beyond += q > 0.5 * widened.size(k) + 0.003 + 1e-9;
      }
      EXPECT_LE(below, 1) << sample;
      EXPECT_LE(beyond, 1) << sample;
    }
  }
}

// A box lying on its side above the table (its bottom 3 cm up) or tilted off the table normal
// is not widened: low points are the base of an object standing on the table.
TEST(SupportedShapes, ABoxAboveTheTableOrTiltedIsNotWidenedOverLowPoints) {
  Table table;
  table.normal = Vector3d::UnitZ();
  table.offset = 0.0;
  Box box;
  box.size = Vector3d(0.05, 0.04, 0.03);
  box.center = Vector3d(0, 0, 0.045);
  std::vector<Vector3d> low;  // ten at each end, so the robust extent trims none of either
  for (int k = 0; k < 10; ++k) {
    low.push_back(Vector3d(0.2, 0, 0.003));
    low.push_back(Vector3d(-0.2, 0, 0.003));
  }
  const Box above = widened_over_low_points(box, low, table, 0.26, 0.02);
  EXPECT_TRUE(above.size.isApprox(box.size));
  box.center.z() = 0.015;
  box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Vector3d::UnitX()));
  const Box tilted = widened_over_low_points(box, low, table, 0.26, 0.02);
  EXPECT_TRUE(tilted.size.isApprox(box.size));
  box.orientation = Eigen::Quaterniond::Identity();
  const Box standing = widened_over_low_points(box, low, table, 0.26, 0.02);
  EXPECT_NEAR(standing.size.x(), 0.4, 1e-9);
}

}  // namespace
}  // namespace primgrasp::perception
