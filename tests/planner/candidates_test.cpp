#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/candidates.hpp>
#include <random>
#include <set>

#include "support/random_primitives.hpp"

namespace primgrasp {
namespace {

using ::testing::HasSubstr;

CandidateRequest with_density(int density) {
  CandidateRequest request;
  request.density = density;
  return request;
}

Cone full_cone(double base_radius, double height) {
  Cone cone;
  cone.half_angle = std::atan2(base_radius, height);
  cone.height = height;
  return cone;
}

std::size_t count(const Primitive& primitive, int density) {
  return sample_candidates(primitive, with_density(density)).size();
}

TEST(Candidates, CylinderCountsMatchGraspIt) {
  const Cylinder cylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.05, 0.1};
  // Mode 2: P = 3, S = 8, R = 4: ends 2 x 4 + sides 3 x 8 x 2 thumbs = 56, GraspIt!'s count.
  EXPECT_EQ(count(cylinder, 2), 56u);
  // Mode 1: P = 1, S = 4, R = 2: 2 x 2 + 1 x 4 x 2 = 12.
  EXPECT_EQ(count(cylinder, 1), 12u);
  // Mode 3: P = 2 (100/80) + 3 = 5, S = 16 (50/50) + 16 = 32, R = 4, flips: 8 + 5 x 32 x 4.
  EXPECT_EQ(count(cylinder, 3), 648u);
}

TEST(Candidates, SphereCountsWithoutGraspItsDuplicateAzimuths) {
  const Sphere sphere{Eigen::Vector3d::Zero(), 0.04};
  // Mode 2, S = 8, R = 4: poles + rings at 45, 90, 135 deg with int(8 sin theta) + 1 = 6, 9, 6
  // azimuths = 23 directions, 92 candidates. GraspIt! gets 104 because its azimuth loop runs
  // to 2 pi inclusive and repeats phi = 0 on each of the 3 rings (26 directions x 4 rolls).
  EXPECT_EQ(count(sphere, 2), 92u);
  EXPECT_EQ(count(sphere, 2) + 3 * 4, 104u);
  // Mode 1, S = 4, R = 2: poles + the equator with 5 azimuths = 7 directions.
  EXPECT_EQ(count(sphere, 1), 14u);
  // Mode 3, S = 16 (40/50) + 16 = 16, R = 4: 7 rings of 7, 12, 15, 17, 15, 12, 7 + 2 poles.
  EXPECT_EQ(count(sphere, 3), (2u + 85u) * 4u);
}

TEST(Candidates, BoxCountsMatchGraspIt) {
  const Box box{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.06, 0.08, 0.1),
                Eigen::Quaterniond::Identity()};
  // Mode 2: grid 1, 1, 3 along x, y, z: faces +-x 1x3, +-y 3x1, +-z 1x1 = 14 points, 2 thumbs.
  EXPECT_EQ(count(box, 2), 28u);
  EXPECT_EQ(count(box, 1), 12u);  // 6 faces x 1 x 2 thumbs
  // Mode 3: grid 3, 3, 5: faces 3x5, 5x3, 3x3 twice = 78 points, 4 thumbs.
  EXPECT_EQ(count(box, 3), 312u);
}

TEST(Candidates, ConeCountsMatchGraspIt) {
  const Cone cone = full_cone(0.04, 0.1);
  // Mode 2: slant 107.7 mm -> P = 3, S = 8, R = 4: ends 8 + sides 3 x 8 x 2 + rim 8 x 2 = 72.
  EXPECT_EQ(count(cone, 2), 72u);
  EXPECT_EQ(count(cone, 1), 4u + 4u * 2u + 4u * 2u);  // P 1, S 4, R 2
  // Mode 3: P = 2 (107/80) + 3 = 5, S = 16, R = 4, flips: 8 + 5 x 16 x 4 + 16 x 4.
  EXPECT_EQ(count(cone, 3), 392u);
}

TEST(Candidates, PlanePatchCounts) {
  const PlanePatch patch{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                         Eigen::Vector3d::UnitX(), 0.1, 0.06};
  EXPECT_EQ(count(patch, 2), 3u * 1u * 2u);  // grid 3 x 1, 2 thumbs
  EXPECT_EQ(count(patch, 1), 2u);
  EXPECT_EQ(count(patch, 3), 5u * 3u * 4u);
}

TEST(Candidates, SizeGatesCompareDiametersWithTheSpan) {
  // Radius 0.1 m: a 200 mm diameter is beyond the 180 mm span (GraspIt! let radii up to
  // 180 mm through). The side grasps with the thumb along the 0.1 m axis remain.
  const Cylinder wide{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.1, 0.1};
  const auto wide_candidates = sample_candidates(wide);
  ASSERT_FALSE(wide_candidates.empty());
  for (const GraspCandidate& c : wide_candidates) {
    EXPECT_THAT(c.label, HasSubstr("axial")) << c.label;
  }
  // Radius 0.085 m still fits.
  const Cylinder fits{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.085, 0.1};
  EXPECT_EQ(sample_candidates(fits).size(), 56u);  // S = 8 (85/100) + 8 = 8
  EXPECT_TRUE(sample_candidates(Sphere{Eigen::Vector3d::Zero(), 0.1}).empty());
  EXPECT_FALSE(sample_candidates(Sphere{Eigen::Vector3d::Zero(), 0.085}).empty());
  // A short cylinder (a coin): no wrap, the fingers need 28 mm.
  const Cylinder coin{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.02, 0.01};
  for (const GraspCandidate& c : sample_candidates(coin)) {
    EXPECT_THAT(c.label, ::testing::Not(HasSubstr("wrap"))) << c.label;
  }
  // A box 0.25 m long in x: no thumb along x.
  const Box bar{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.25, 0.05, 0.05),
                Eigen::Quaterniond::Identity()};
  for (const GraspCandidate& c : sample_candidates(bar)) {
    EXPECT_LT(std::abs(c.thumb_direction().x()), 1e-12) << c.label;
  }
}

/// Checks every documented property of one candidate of `primitive`.
void expect_well_formed(const GraspCandidate& c, const Primitive& primitive,
                        const CandidateRequest& request) {
  SCOPED_TRACE(c.label);
  const Eigen::Matrix3d R = c.start_pose.linear();
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(c.approach().norm(), 1.0, 1e-12);
  EXPECT_NEAR(c.thumb_direction().dot(c.approach()), 0.0, 1e-12);
  // The start is `standoff` before the surface point on the approach line ...
  EXPECT_LT((c.start_pose.translation() + request.standoff * c.approach() - c.surface_point).norm(),
            1e-12);
  // ... the surface point is on the surface, the start is exactly standoff from the solid
  // (so no part of the ray before the surface point touches it: it lies in that ball) and
  // the ray enters the solid right after the surface point.
  EXPECT_NEAR(signed_distance(primitive, c.surface_point), 0.0, 1e-9);
  EXPECT_NEAR(signed_distance(primitive, c.start_pose.translation()), request.standoff, 1e-9);
  EXPECT_LT(signed_distance(primitive, c.surface_point + 1e-4 * c.approach()), -1e-6);
  EXPECT_GT(signed_distance(primitive, c.surface_point - 1e-4 * c.approach()), 0.99e-4);
}

TEST(Candidates, EveryCandidateApproachesTheSurfaceFromTheStandoff) {
  std::mt19937_64 rng(17);
  int checked = 0;
  for (int type = 0; type < 6; ++type) {
    for (int trial = 0; trial < 8; ++trial) {
      const Primitive primitive = testing::random_primitive(type, rng, 0.02, 0.25);
      for (int density : {1, 2, 3}) {
        const CandidateRequest request = with_density(density);
        for (const GraspCandidate& c : sample_candidates(primitive, request)) {
          expect_well_formed(c, primitive, request);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 5000);
}

// A sphere below small_sphere_wrap_radius gets, after each spherical candidate's rolls, the
// same approaches and rolls again as cylindrical wraps; a sphere at the radius gets none.
TEST(Candidates, SmallSpheresAreAlsoWrappedAtEveryApproachAndRoll) {
  CandidateRequest request;
  request.small_sphere_wrap_radius = 0.04;
  const Sphere small{Eigen::Vector3d(0, 0, 0.035), 0.035};
  const std::vector<GraspCandidate> plain = sample_candidates(small);
  const std::vector<GraspCandidate> wrapped = sample_candidates(small, request);
  ASSERT_EQ(wrapped.size(), 2 * plain.size());
  std::size_t wraps = 0;
  for (const GraspCandidate& c : wrapped) {
    if (c.pregrasp != Pregrasp::Cylindrical) continue;
    ++wraps;
    EXPECT_NE(c.label.find(" wrap r"), std::string::npos) << c.label;
  }
  EXPECT_EQ(wraps, plain.size());
  // Each spherical candidate has its wrap: the same start pose, rolled the same.
  for (const GraspCandidate& spherical : plain) {
    const std::string base = spherical.label.substr(0, spherical.label.rfind(" r"));
    const std::string roll = spherical.label.substr(spherical.label.rfind(" r"));
    const auto wrap = std::find_if(wrapped.begin(), wrapped.end(), [&](const GraspCandidate& c) {
      return c.label == base + " wrap" + roll;
    });
    ASSERT_NE(wrap, wrapped.end()) << spherical.label;
    EXPECT_TRUE(wrap->start_pose.isApprox(spherical.start_pose, 1e-12)) << spherical.label;
    EXPECT_EQ(wrap->roll, spherical.roll);
  }
  const Sphere at_the_radius{Eigen::Vector3d(0, 0, 0.04), 0.04};
  EXPECT_EQ(sample_candidates(at_the_radius, request).size(),
            sample_candidates(at_the_radius).size());
  request.small_sphere_wrap_radius = -0.01;
  EXPECT_THROW(sample_candidates(small, request), InputError);
}

TEST(Candidates, PregraspsFollowThePrimitive) {
  const Sphere sphere{Eigen::Vector3d(0, 0, 0.1), 0.04};
  const auto sphere_candidates = sample_candidates(sphere);
  for (const GraspCandidate& c : sphere_candidates) EXPECT_EQ(c.pregrasp, Pregrasp::Spherical);
  // The first comes from the top (the sampling frame's z is up).
  EXPECT_LT((sphere_candidates.front().approach() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_EQ(sphere_candidates.front().label, "sphere pole top r0");

  const Cylinder cylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.05, 0.1};
  for (const GraspCandidate& c : sample_candidates(cylinder)) {
    const bool end = c.label.rfind("cylinder end", 0) == 0;
    EXPECT_EQ(c.pregrasp, end ? Pregrasp::Spherical : Pregrasp::Cylindrical) << c.label;
    if (c.label.find("wrap") != std::string::npos) {  // thumb tangential: across the axis
      EXPECT_NEAR(c.thumb_direction().z(), 0.0, 1e-12);
      EXPECT_NEAR(c.thumb_direction().dot(c.surface_point.normalized()), 0.0, 1e-12);
    }
    if (c.label.find("axial") != std::string::npos) {
      EXPECT_NEAR(std::abs(c.thumb_direction().z()), 1.0, 1e-12);
    }
  }
  const Box box{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.06, 0.08, 0.1),
                Eigen::Quaterniond::Identity()};
  for (const GraspCandidate& c : sample_candidates(box)) {
    EXPECT_EQ(c.pregrasp, Pregrasp::Cylindrical);
    EXPECT_NEAR(c.thumb_direction().cwiseAbs().maxCoeff(), 1.0, 1e-12);  // along a box axis
  }
  // The box's start offset uses its half extent: the +z face is 50 mm from the centre.
  const auto box_candidates = sample_candidates(box);
  for (const GraspCandidate& c : box_candidates) {
    if (c.label.rfind("box face +z", 0) == 0) {
      EXPECT_NEAR(c.start_pose.translation().z(), 0.05 + 0.08, 1e-12);
    }
  }
}

TEST(Candidates, RigidMotionMovesTheCandidates) {
  std::mt19937_64 rng(3);
  for (int type = 0; type < 6; ++type) {
    for (int trial = 0; trial < 5; ++trial) {
      const Primitive primitive = testing::random_primitive(type, rng, 0.02, 0.2);
      const Eigen::Isometry3d T = testing::random_motion(rng);
      CandidateRequest request = with_density(1 + trial % 3);
      const auto original = sample_candidates(primitive, request);
      request.sampling_frame = T.linear() * request.sampling_frame;
      const auto moved = sample_candidates(transformed(primitive, T), request);
      ASSERT_EQ(moved.size(), original.size()) << type_name(primitive);
      for (std::size_t i = 0; i < moved.size(); ++i) {
        SCOPED_TRACE(original[i].label);
        EXPECT_EQ(moved[i].label, original[i].label);
        EXPECT_EQ(moved[i].pregrasp, original[i].pregrasp);
        EXPECT_NEAR(moved[i].roll, original[i].roll, 1e-12);
        EXPECT_TRUE(moved[i].start_pose.isApprox(T * original[i].start_pose, 1e-9));
        EXPECT_LT((moved[i].surface_point - T * original[i].surface_point).norm(), 1e-9);
      }
    }
  }
}

TEST(Candidates, NoTwoCandidatesAreIdentical) {
  std::mt19937_64 rng(8);
  for (int type = 0; type < 6; ++type) {
    for (int density : {1, 2, 3}) {
      const Primitive primitive = testing::random_primitive(type, rng, 0.03, 0.17);
      const auto candidates = sample_candidates(primitive, with_density(density));
      std::set<std::string> labels;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        EXPECT_TRUE(labels.insert(candidates[i].label).second) << candidates[i].label;
        for (std::size_t j = i + 1; j < candidates.size(); ++j) {
          const bool same_pose = candidates[i].start_pose.isApprox(candidates[j].start_pose, 1e-9);
          EXPECT_FALSE(same_pose && candidates[i].pregrasp == candidates[j].pregrasp)
              << candidates[i].label << " and " << candidates[j].label;
        }
      }
    }
  }
}

TEST(Candidates, ObjectCandidatesRecordThePrimitiveIndex) {
  Object bottle;
  bottle.primitives.push_back(
      Cylinder{Eigen::Vector3d(0, 0, 0.075), Eigen::Vector3d::UnitZ(), 0.035, 0.15});
  bottle.primitives.push_back(Sphere{Eigen::Vector3d(0, 0, 0.17), 0.03});
  const auto all = sample_candidates(bottle);
  const std::size_t cylinder_count = sample_candidates(bottle.primitives[0]).size();
  ASSERT_EQ(all.size(), cylinder_count + sample_candidates(bottle.primitives[1]).size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].primitive_index, i < cylinder_count ? 0u : 1u);
  }
}

TEST(Candidates, BoxFaceFlipsDoubleTheBoxOrientations) {
  const Box box{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.06, 0.08, 0.1),
                Eigen::Quaterniond::Identity()};
  CandidateRequest request;
  request.box_face_flips = true;
  const auto flipped = sample_candidates(box, request);
  // GraspIt!'s 28 of mode 2 (BoxCountsMatchGraspIt) and their 180 deg flips.
  EXPECT_EQ(flipped.size(), 56u);
  std::set<std::string> labels;
  for (const GraspCandidate& c : flipped) labels.insert(c.label);
  for (const GraspCandidate& c : sample_candidates(box)) {
    const std::string stem = c.label.substr(0, c.label.rfind(" t") + 2);
    const std::string flip = stem + (c.label.substr(stem.size()) == "0" ? "180" : "270");
    EXPECT_TRUE(labels.count(c.label)) << c.label;
    EXPECT_TRUE(labels.count(flip)) << flip;
  }
  // Patches keep two orientations below mode 3.
  const PlanePatch patch{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                         Eigen::Vector3d::UnitX(), 0.1, 0.1};
  EXPECT_EQ(sample_candidates(patch, request).size(), sample_candidates(patch).size());
}

/// A thin cylinder lying along x on a z-up table at z = 0 (the spectacle case).
Cylinder lying_case() {
  return Cylinder{Eigen::Vector3d(0, 0, 0.025), Eigen::Vector3d::UnitX(), 0.025, 0.16};
}

TEST(Candidates, RaisedVariantsOfTopGraspsOnLowObjects) {
  CandidateRequest request;
  const auto plain = sample_candidates(lying_case(), request);
  for (const GraspCandidate& c : plain) EXPECT_FALSE(c.max_approach.has_value()) << c.label;
  request.table = Table{};
  const auto with_table = sample_candidates(lying_case(), request);
  // Density 2, r 25 mm, h 160 mm: 3 planes x 8 azimuths; the azimuth from the top, wrap and
  // axial, on each plane gets a variant (the 45 deg ones are steeper than 30 deg).
  ASSERT_EQ(with_table.size(), plain.size() + 6u);
  std::size_t p = 0;
  for (std::size_t i = 0; i < with_table.size(); ++i) {
    const GraspCandidate& c = with_table[i];
    if (!c.max_approach) {
      EXPECT_EQ(c.label, plain[p++].label);  // the originals, in order
      continue;
    }
    const GraspCandidate& original = with_table[i - 1];  // right after its original
    SCOPED_TRACE(c.label);
    EXPECT_EQ(c.label, original.label + " raised");
    EXPECT_DOUBLE_EQ(*c.max_approach, request.standoff);
    EXPECT_LT(c.approach().z(), -1.0 + 1e-12);
    EXPECT_TRUE(c.start_pose.linear().isApprox(original.start_pose.linear(), 1e-12));
    EXPECT_LT((c.surface_point - original.surface_point).norm(), 1e-12);
    // Closing pose (start + max_approach along the approach): the palm open_finger_reach
    // above the table, on the original's approach line.
    const Eigen::Vector3d closing = c.start_pose.translation() + *c.max_approach * c.approach();
    EXPECT_NEAR(closing.z(), request.open_finger_reach, 1e-12);
    EXPECT_LT((closing - c.surface_point).cross(c.approach()).norm(), 1e-12);
  }
  EXPECT_EQ(p, plain.size());
}

TEST(Candidates, RaisedVariantRule) {
  GraspCandidate c;
  c.surface_point = Eigen::Vector3d(0, 0, 0.05);
  c.label = "test";
  const double reach = 0.115;
  const double tilt = M_PI / 6.0;
  auto aim = [&](const Eigen::Vector3d& approach) {
    c.start_pose.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), approach.normalized())
            .toRotationMatrix();
    c.start_pose.translation() = c.surface_point - 0.08 * approach.normalized();
  };
  aim(-Eigen::Vector3d::UnitZ());
  auto raised = raised_variant(c, Table{}, 0.08, reach, tilt);
  ASSERT_TRUE(raised.has_value());
  EXPECT_NEAR(raised->start_pose.translation().z(), 0.115 + 0.08, 1e-12);
  // A high surface point (the fingers stay above the table), a side approach, one tilted past
  // max_tilt: none.
  c.surface_point.z() = 0.12;
  aim(-Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(raised_variant(c, Table{}, 0.08, reach, tilt).has_value());
  c.surface_point.z() = 0.05;
  aim(Eigen::Vector3d::UnitX());
  EXPECT_FALSE(raised_variant(c, Table{}, 0.08, reach, tilt).has_value());
  aim(Eigen::Vector3d(1, 0, -1));  // 45 deg
  EXPECT_FALSE(raised_variant(c, Table{}, 0.08, reach, tilt).has_value());
  // Tilted by 20 deg: the palm closes where the fingertips, reach ahead, reach the table:
  // surface height - d cos a ... d = reach - h / cos a before the surface point.
  const double a = 20.0 * M_PI / 180.0;
  aim(Eigen::Vector3d(std::sin(a), 0, -std::cos(a)));
  raised = raised_variant(c, Table{}, 0.08, reach, tilt);
  ASSERT_TRUE(raised.has_value());
  const Eigen::Vector3d closing = raised->start_pose.translation() + 0.08 * raised->approach();
  EXPECT_NEAR(closing.z(), reach * std::cos(a), 1e-12);
  // A table that is not unit and not at 0: heights are measured from it, in metres.
  Table tilted_scale{Eigen::Vector3d(0, 0, 2), -0.02};  // z = 0.01 plane
  aim(-Eigen::Vector3d::UnitZ());
  raised = raised_variant(c, tilted_scale, 0.08, reach, tilt);
  ASSERT_TRUE(raised.has_value());
  EXPECT_NEAR(raised->start_pose.translation().z(), 0.01 + 0.115 + 0.08, 1e-12);
}

TEST(Candidates, RaisedVariantsMoveWithObjectAndTable) {
  std::mt19937_64 rng(5);
  CandidateRequest request;
  request.table = Table{};
  const auto original = sample_candidates(lying_case(), request);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d T = testing::random_motion(rng);
    CandidateRequest moved_request = request;
    moved_request.sampling_frame = T.linear();
    moved_request.table = Table{T.linear() * Eigen::Vector3d::UnitZ(), 0.0};
    moved_request.table->offset = -moved_request.table->normal.dot(T.translation());
    const auto moved = sample_candidates(transformed(Primitive(lying_case()), T), moved_request);
    ASSERT_EQ(moved.size(), original.size());
    for (std::size_t i = 0; i < moved.size(); ++i) {
      SCOPED_TRACE(original[i].label);
      EXPECT_EQ(moved[i].label, original[i].label);
      EXPECT_EQ(moved[i].max_approach.has_value(), original[i].max_approach.has_value());
      EXPECT_TRUE(moved[i].start_pose.isApprox(T * original[i].start_pose, 1e-9));
    }
  }
}

TEST(Candidates, BadRequestsThrowWithMessage) {
  const Sphere sphere{Eigen::Vector3d::Zero(), 0.04};
  EXPECT_THAT([&] { sample_candidates(sphere, with_density(4)); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("candidates: density: must be 1, 2 or 3, got 4")));
  CandidateRequest request;
  request.standoff = -0.01;
  EXPECT_THAT([&] { sample_candidates(sphere, request); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("standoff: must be finite and >= 0")));
  request = {};
  request.sampling_frame = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THAT(
      [&] { sample_candidates(sphere, request); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("sampling_frame: must be a rotation")));
  request = {};
  request.open_finger_reach = 0.0;
  EXPECT_THAT([&] { sample_candidates(sphere, request); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("candidates: open_finger_reach: must be finite and positive, got 0")));
  request = {};
  request.raise_max_tilt = 2.0;
  EXPECT_THAT(
      [&] { sample_candidates(sphere, request); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("raise_max_tilt: must be in [0, pi/2)")));
  request = {};
  request.table = Table{Eigen::Vector3d::Zero(), 0.0};
  EXPECT_THAT([&] { sample_candidates(sphere, request); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("candidates: table: normal must be")));
  EXPECT_THAT(
      [&] {
        sample_candidates(Sphere{Eigen::Vector3d::Zero(), -0.04});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("radius")));
}

}  // namespace
}  // namespace primgrasp
