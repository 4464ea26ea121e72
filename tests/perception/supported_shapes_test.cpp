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

}  // namespace
}  // namespace primgrasp::perception
