// The FCL scene of hand, object and table: distances against analytic values, bounds,
// collision, contact normals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/tessellate.hpp>
#include <primgrasp/planner/contact_world.hpp>
#include <random>

#include "approach_to_contact.hpp"
#include "box_triangle_distance.hpp"
#include "support/grasp_fixtures.hpp"
#include "support/test_data.hpp"

namespace primgrasp {
namespace {

using testing::barrett;
using ::testing::HasSubstr;

Eigen::Isometry3d random_pose(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

/// Exact distance from a box link shape (posed) to a sphere: point-box distance minus radius.
double box_sphere_distance(const LinkShape& s, const Eigen::Isometry3d& T_object_shape,
                           const Sphere& sphere) {
  const Eigen::Vector3d c = T_object_shape.inverse() * sphere.center;
  const Eigen::Vector3d h = 0.5 * s.box_size;
  const Eigen::Vector3d q = c.cwiseMax(-h).cwiseMin(h);
  return (c - q).norm() - sphere.radius;
}

TEST(ContactWorld, LinkDistanceMatchesAnalyticBoxToSphere) {
  // The tessellated sphere lies within the chord error (0.1 mm) of the true one, on either
  // side (its rings keep the area): the mesh distance is the analytic one within 1e-4.
  const Sphere sphere{{0.01, -0.02, 0.03}, 0.04};
  const GraspObject model(testing::object_of(sphere));
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Spherical).dofs);
  std::mt19937_64 rng(1);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    world.set_configuration(random_pose(rng, 0.15), state);
    for (size_t l = 0; l < barrett().links().size(); ++l) {
      const HandLink& link = barrett().links()[l];
      if (link.shapes.size() != 1 || link.shapes[0].type != LinkShape::Type::Box) continue;
      const double analytic =
          box_sphere_distance(link.shapes[0], world.link_pose(l) * link.shapes[0].origin, sphere);
      if (analytic <= 1e-3) continue;  // intersecting: distance is 0 by contract
      const double d = world.distance_to_object(static_cast<int>(l)).distance;
      EXPECT_GE(d, analytic - 1e-4 - 1e-6) << i << " " << link.name;
      EXPECT_LE(d, analytic + 1e-4 + 1e-6) << i << " " << link.name;
      EXPECT_LE(world.object_distance_lower_bound(static_cast<int>(l)), d + 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(ContactWorld, NearestPointsLieOnObjectAndLinkAndContactNormalPointsOut) {
  const Sphere sphere{{0, 0, 0}, 0.05};
  const Object object = testing::object_of(sphere);
  const GraspObject model(object);
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(2);
  for (int i = 0; i < 100; ++i) {
    world.set_configuration(random_pose(rng, 0.2), state);
    const int palm = *barrett().link_index("bh_palm_link");
    const LinkObjectDistance d = world.distance_to_object(palm);
    if (d.distance <= 1e-3) continue;
    EXPECT_NEAR((d.p_link - d.p_object).norm(), d.distance, 1e-6);
    EXPECT_LT(std::abs(signed_distance(object, d.p_object)), 1.01e-4);
    const Contact c = world.contact(palm, d);
    EXPECT_NEAR(c.position.norm(), sphere.radius, 1e-9);  // projected on the true sphere
    EXPECT_GT(c.normal.dot(c.position.normalized()), 1 - 1e-9);
    // Plastic palm on a plastic object.
    EXPECT_DOUBLE_EQ(c.mu, friction_coefficient(Material::Plastic, Material::Plastic));
    EXPECT_DOUBLE_EQ(world.contact(palm, d, 0.7).mu, 0.7);
  }
}

TEST(ContactWorld, DistanceInvariantUnderRigidMotionOfEverything) {
  const Box box{{0.02, 0.01, -0.03}, {0.06, 0.08, 0.1}, Eigen::Quaterniond::Identity()};
  const GraspObject model(testing::object_of(box));
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Pinch).dofs);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Isometry3d motion = random_pose(rng, 0.5);
    const GraspObject moved(testing::object_of(transformed(Primitive(box), motion)));
    ContactWorld a(model, hand), b(moved, hand);
    const Eigen::Isometry3d T_palm = random_pose(rng, 0.2);
    a.set_configuration(T_palm, state);
    b.set_configuration(motion * T_palm, state);
    for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
      if (!hand.has_geometry(l)) continue;
      const double da = a.distance_to_object(l).distance, db = b.distance_to_object(l).distance;
      EXPECT_NEAR(da, db, 1e-6) << i << " " << l;  // a box's mesh is exact: no chord error
    }
  }
}

TEST(ContactWorld, LinkPosesAfterManyConfigurationsEqualAFreshForwardKinematicsPass) {
  // set_configuration poses again only the links below a changed joint, and set_palm_pose
  // moves them all: after any sequence the poses are the palm's times a full pass, bit for bit.
  const GraspObject model(testing::upright_cylinder());
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick_dof(0, static_cast<int>(barrett().dofs().size()) - 1);
  std::uniform_int_distribution<int> pick_action(0, 5);
  HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  Eigen::Isometry3d palm = random_pose(rng, 0.1);
  int compared = 0;
  for (int step = 0; step < 400; ++step) {
    const int action = pick_action(rng);
    if (action <= 2) {  // one DOF moves, as a closing step does
      const int dof = pick_dof(rng);
      const HandDof& d = barrett().dofs()[dof];
      std::uniform_real_distribution<double> value(d.lower, d.upper);
      state.set_dof(barrett(), dof, value(rng));
      world.set_configuration(palm, state);
    } else if (action == 3) {  // the palm moves (a back-off), joints held
      palm = random_pose(rng, 0.1);
      world.set_palm_pose(palm);
    } else if (action == 4) {  // both move
      palm = random_pose(rng, 0.1);
      state = barrett().state_at(barrett().pregrasp(Pregrasp::Spherical).dofs);
      world.set_configuration(palm, state);
    } else {  // nothing changes
      world.set_configuration(palm, state);
    }
    const std::vector<Eigen::Isometry3d> full = barrett().link_poses(state.joints());
    for (size_t l = 0; l < full.size(); ++l) {
      const Eigen::Matrix4d expected = (palm * full[l]).matrix();
      const Eigen::Matrix4d actual = world.link_pose(static_cast<int>(l)).matrix();
      ASSERT_EQ(0, std::memcmp(expected.data(), actual.data(), sizeof(expected)))
          << "step " << step << " action " << action << " link " << l;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400 * static_cast<int>(barrett().links().size()));
}

TEST(ContactWorld, TableDistanceIsTheLowestPointOfTheLink) {
  const GraspObject model(testing::ball());
  const HandCollisionModel hand(barrett());
  const Table table{Eigen::Vector3d(0.3, -0.2, 1).normalized(), -0.05};
  ContactWorld world(model, hand, table);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Hook).dofs);
  std::mt19937_64 rng(4);
  for (int i = 0; i < 50; ++i) {
    world.set_configuration(random_pose(rng, 0.3), state);
    for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
      const HandLink& link = barrett().links()[l];
      if (!hand.has_geometry(l)) continue;
      // Sampled surface points: never below the analytic value, and close to it (1 mm grid).
      double lowest = std::numeric_limits<double>::infinity();
      for (const LinkShape& s : link.shapes)
        for (const Eigen::Vector3d& p : testing::shape_surface_points(s, 1e-3))
          lowest = std::min(lowest, table.normal.dot(world.link_pose(l) * p) + table.offset);
      const double d = world.distance_to_table(l);
      EXPECT_LE(d, lowest + 1e-9) << link.name;
      EXPECT_GE(d, lowest - 1e-3) << link.name;
    }
  }
}

TEST(ContactWorld, PrimitiveAndMeshLinkGeometryAgree) {
  const GraspObject model(testing::upright_cylinder());
  const HandCollisionModel primitives(barrett(), LinkGeometry::Primitives);
  const HandCollisionModel meshes(barrett(), LinkGeometry::Meshes);
  ContactWorld a(model, primitives), b(model, meshes);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Spherical).dofs);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Isometry3d T = random_pose(rng, 0.2);
    a.set_configuration(T, state);
    b.set_configuration(T, state);
    for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
      if (!primitives.has_geometry(l)) continue;
      const double da = a.distance_to_object(l).distance, db = b.distance_to_object(l).distance;
      if (da < 1e-3) continue;
      // The link meshes are the shapes tessellated (chord error of the hands module).
      EXPECT_NEAR(da, db, 1e-3) << i << " " << barrett().links()[l].name;
    }
  }
}

TEST(ContactWorld, MeshLinkCollidesWithAMeshObjectWhenCrossingIt) {
  // FCL collides two BVH models only when their bounding volumes are of one type: a mesh link
  // must meet a mesh object's OBB tree with one of its own, or no crossing is ever found.
  Object box;
  box.name = "mesh_box";
  box.mesh = MeshBody{};
  box.mesh->mesh = tessellate(Box{{0, 0, 0}, {0.4, 0.4, 0.4}, Eigen::Quaterniond::Identity()});
  const GraspObject model(box);
  const HandCollisionModel meshes(barrett(), LinkGeometry::Meshes);
  ContactWorld world(model, meshes);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  const int palm = *barrett().link_index("bh_palm_link");
  world.set_configuration(testing::palm_pose({0, 0, 0.2}, {0, 0, 1}, {1, 0, 0}), state);
  EXPECT_TRUE(world.collides_with_object(palm));  // crossing the top face
  world.set_configuration(testing::palm_pose({0, 0, 0.3}, {0, 0, 1}, {1, 0, 0}), state);
  EXPECT_FALSE(world.collides_with_object(palm));
}

TEST(ContactWorld, CollisionWhenCrossingOrInside) {
  const Object box = testing::object_of(Box{{0, 0, 0}, {0.4, 0.4, 0.4}});
  const GraspObject model(box);
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  const int palm = *barrett().link_index("bh_palm_link");
  world.set_configuration(testing::palm_pose({0, 0, 0}, {0, 0, 1}, {1, 0, 0}), state);
  EXPECT_TRUE(world.collides_with_object(palm));  // wholly inside
  world.set_configuration(testing::palm_pose({0, 0, 0.2}, {0, 0, 1}, {1, 0, 0}), state);
  EXPECT_TRUE(world.collides_with_object(palm));  // crossing the top face
  world.set_configuration(testing::palm_pose({0, 0, 0.3}, {0, 0, 1}, {1, 0, 0}), state);
  EXPECT_FALSE(world.collides_with_object(palm));
}

TEST(ApproachToContact, StopsInTheContactBandOnAFace) {
  // Straight down onto a box top face: the hand ends 0 < d < band above it, and the travel is
  // the gap, whichever link touches first.
  const Object box = testing::object_of(Box{{0, 0, 0}, {0.4, 0.4, 0.1}});
  const GraspObject model(box);
  const HandCollisionModel hand(barrett());
  ContactWorld world(model, hand);
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  for (double band : {2e-4, 1e-3}) {
    ApproachRequest request;
    request.contact_band = band;
    const ApproachResult r = approach_to_contact(
        world, state, testing::palm_pose({0, 0, 0.2}, {0, 0, -1}, {1, 0, 0}), request);
    ASSERT_TRUE(r.made_contact) << r.rejected;
    EXPECT_GT(r.distance, 0.0);
    EXPECT_LT(r.distance, band);
    EXPECT_LT(r.steps, 20);  // a face head-on converges in a step or two
  }
}

/// A palm pose with its position uniform in `box` grown by `margin` and a uniform rotation.
Eigen::Isometry3d pose_near(std::mt19937_64& rng, const Eigen::AlignedBox3d& box, double margin) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  T.linear() = q.normalized().toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    std::uniform_real_distribution<double> u(box.min()[k] - margin, box.max()[k] + margin);
    T.translation()[k] = u(rng);
  }
  return T;
}

/// The exact distance of a box link to the mesh: every triangle by the analytic box-triangle
/// distance (tested against a brute force over feature pairs in box_triangle_distance_test).
double exhaustive_box_mesh_distance(const ContactWorld& world, int link) {
  const LinkShape& shape = barrett().links()[link].shapes[0];
  const Eigen::Isometry3d T_shape_object = (world.link_pose(link) * shape.origin).inverse();
  const TriangleMesh& mesh = world.object().mesh();
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d half = 0.5 * shape.box_size;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = T_shape_object * mesh.vertices[t[0]],
                          b = T_shape_object * mesh.vertices[t[1]],
                          c = T_shape_object * mesh.vertices[t[2]];
    if (box_triangle_gap(half, a, b, c) >= best) continue;  // a lower bound (tested)
    best = std::min(best, box_triangle_distance(half, a, b, c).distance);
  }
  return best;
}

/// What expect_matches_fcl counted.
struct FclComparison {
  int positive = 0;   ///< links compared at a positive distance
  int box_links = 0;  ///< box links compared
  int gjk_off = 0;    ///< box links where FCL's GJK is more than 1 um above the exact distance
};

/// distance_to_object against FCL's own traversal (fcl_distance_to_object) for every link of
/// the hand at `T`: never above it (GJK's answer is the distance of two points of the
/// bodies), equal within GJK's tolerance on the palm's cylinder, the exact distance on box
/// links; nearest points `distance` apart, the lower bound below it.
void expect_matches_fcl(const ContactWorld& world, const std::string& where,
                        FclComparison& counts) {
  for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
    if (!world.hand().has_geometry(l)) continue;
    const LinkObjectDistance fast = world.distance_to_object(l);
    const LinkObjectDistance exact = world.fcl_distance_to_object(l);
    EXPECT_LE(fast.distance, exact.distance + 1e-6) << where << " link " << l;
    const HandLink& link = barrett().links()[l];
    if (!world.object().exact_primitives() && link.shapes.size() == 1 &&
        link.shapes[0].type == LinkShape::Type::Box) {
      // The box links' leaves are exact: the descent prunes nothing it should not.
      EXPECT_NEAR(fast.distance, exhaustive_box_mesh_distance(world, l), 1e-12)
          << where << " link " << l;
      ++counts.box_links;
      counts.gjk_off += fast.distance < exact.distance - 1e-6;
    } else {
      // GJK stops within its tolerance of the true distance, from above: on the palm's curved
      // cylinder up to about 1e-3 of the distance; on a box link against an exact piece, which
      // distance_to_object meets in closed form (primitive_distance_test checks it against
      // brute force), up to about 1e-2.
      const bool closed_form = world.object().exact_primitives() && link.shapes.size() == 1 &&
                               link.shapes[0].type == LinkShape::Type::Box;
      EXPECT_GE(fast.distance,
                exact.distance - std::max(1e-6, (closed_form ? 2e-2 : 2e-3) * exact.distance))
          << where << " link " << l;
    }
    EXPECT_LE(world.object_distance_lower_bound(l), fast.distance + 1e-12)
        << where << " link " << l;
    if (exact.distance <= 0.0) continue;
    ++counts.positive;
    EXPECT_NEAR((fast.p_link - fast.p_object).norm(), fast.distance, 1e-6)
        << where << " link " << l;
    // The nearest points are unique but for ties (a face parallel to a face): within 1 mm.
    if (exact.distance > 1e-3 && std::abs(fast.distance - exact.distance) < 1e-6) {
      EXPECT_LT((fast.p_object - exact.p_object).norm(), 1e-3) << where << " link " << l;
    }
  }
}

TEST(ContactWorld, MeshDistanceMatchesFclNearTheMug) {
  PRIMGRASP_REQUIRE_DATA(data);
  const GraspObject model(testing::graspit_mug(data));
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(11);
  FclComparison counts;
  int near = 0;
  // Independent poses (fresh worlds: no cached triangle) ...
  for (int i = 0; i < 40; ++i) {
    ContactWorld world(model, hand);
    world.set_configuration(pose_near(rng, model.bounds(), 0.04), state);
    expect_matches_fcl(world, "pose " + std::to_string(i), counts);
  }
  // ... and paths in 1 mm steps, so the cached nearest triangle of the last step starts each
  // query, as in the approach and the closing.
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 12; ++i) {
    ContactWorld world(model, hand);
    Eigen::Isometry3d T = pose_near(rng, model.bounds(), 0.04);
    const Eigen::Vector3d step = 1e-3 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    for (int k = 0; k < 12; ++k, T.translation() += step) {
      world.set_configuration(T, state);
      expect_matches_fcl(world, "path " + std::to_string(i) + "." + std::to_string(k), counts);
      for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l)
        if (hand.has_geometry(l)) {
          const double d = world.distance_to_object(l).distance;
          near += d > 0.0 && d < 5e-3;
          // The nearest point lies on the mesh: on its triangle's plane.
          const LinkObjectDistance fast = world.distance_to_object(l);
          if (fast.triangle < 0) continue;
          const Eigen::Vector3i t = model.mesh().triangles[fast.triangle];
          const Eigen::Vector3d n = face_normal(model.mesh(), fast.triangle);
          EXPECT_LT(std::abs(n.dot(fast.p_object - model.mesh().vertices[t[0]])), 1e-9);
        }
    }
  }
  EXPECT_GT(counts.positive, 500);
  EXPECT_GT(near, 20);  // some within the closing's working range
  // FCL's GJK agrees within 1 um but for a few slivers, where it stops early.
  EXPECT_LT(counts.gjk_off, counts.box_links / 100);
}

TEST(ContactWorld, MeshDistanceMatchesFclOnMeshesOfAFewTriangles) {
  // Hierarchies whose root is a leaf (one triangle) or has leaves for children: the descent's
  // edge cases, which the mug never reaches.
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(41);
  int compared = 0, positive = 0;
  for (int triangles : {1, 2, 3, 5}) {
    Object object;
    object.name = "triangles";
    TriangleMesh mesh;
    // Equilateral, 20 mm from centre to corner, randomly placed. Box links only: on the palm's
    // cylinder FCL's GJK, the reference, strays beyond its tolerance on such large triangles.
    for (int t = 0; t < triangles; ++t) {
      const Eigen::Isometry3d T = random_pose(rng, 0.05);
      for (int k = 0; k < 3; ++k) {
        const double a = 2.0 * M_PI * k / 3.0;
        mesh.vertices.push_back(T * Eigen::Vector3d(0.02 * std::cos(a), 0.02 * std::sin(a), 0.0));
      }
      mesh.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    object.mesh = MeshBody{"triangles.ply", Eigen::Isometry3d::Identity(), 1.0, mesh};
    const GraspObject model(object);
    for (int i = 0; i < 30; ++i) {
      ContactWorld world(model, hand);
      world.set_configuration(pose_near(rng, model.bounds(), 0.03), state);
      for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
        const HandLink& link = barrett().links()[l];
        if (link.shapes.size() != 1 || link.shapes[0].type != LinkShape::Type::Box) continue;
        const std::string where = std::to_string(triangles) + " triangles, pose " +
                                  std::to_string(i) + " link " + std::to_string(l);
        const LinkObjectDistance fast = world.distance_to_object(l);
        EXPECT_NEAR(fast.distance, exhaustive_box_mesh_distance(world, l), 1e-12) << where;
        EXPECT_LE(fast.distance, world.fcl_distance_to_object(l).distance + 1e-6) << where;
        EXPECT_LE(world.object_distance_lower_bound(l), fast.distance + 1e-12) << where;
        if (fast.distance > 0.0) {
          EXPECT_NEAR((fast.p_link - fast.p_object).norm(), fast.distance, 1e-9) << where;
          ++positive;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 400);
  EXPECT_GT(positive, 300);
}

/// For `poses` seeded random palm poses within 3 cm of the mug's bounds (the cylindrical
/// pre-grasp), every link with geometry: f(world, link, exact, where) with `world` a fresh world
/// at the pose (no cached triangle yet) and `exact` the link's exact distance, from another.
template <typename F>
void for_links_near_the_mug(const std::filesystem::path& data, unsigned seed, int poses, F&& f) {
  const GraspObject model(testing::graspit_mug(data));
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < poses; ++i) {
    ContactWorld world(model, hand), reference(model, hand);
    const Eigen::Isometry3d T = pose_near(rng, model.bounds(), 0.03);
    world.set_configuration(T, state);
    reference.set_configuration(T, state);
    for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
      if (!hand.has_geometry(l)) continue;
      f(world, l, reference.distance_to_object(l).distance,
        "pose " + std::to_string(i) + " link " + std::to_string(l));
    }
  }
}

TEST(ContactWorld, ToleratedDistanceBracketsTheExactOneAndIsExactBelowItsThreshold) {
  PRIMGRASP_REQUIRE_DATA(data);
  int loose = 0, exact_below = 0;
  for_links_near_the_mug(
      data, 21, 60, [&](const ContactWorld& world, int l, double exact, const std::string& where) {
        for (const DistanceTolerance tolerance :
             {DistanceTolerance{0.3, 2e-4}, DistanceTolerance{0.5, 5e-3}}) {
          const LinkObjectDistance d = world.distance_to_object(l, tolerance);
          EXPECT_LE(d.lower, exact + 1e-12) << where;
          EXPECT_GE(d.distance, exact - 1e-12) << where;
          EXPECT_GE(d.lower,
                    d.distance -
                        tolerance.relative * std::max(0.0, d.distance - tolerance.exact_below) -
                        1e-12)
              << where;
          loose += d.distance > exact + 1e-9;
          if (d.distance < tolerance.exact_below) {
            ++exact_below;
            EXPECT_NEAR(d.distance, exact, 1e-12) << where;
            EXPECT_EQ(d.lower, d.distance) << where;
          }
          if (exact > 0.0) {
            EXPECT_NEAR((d.p_link - d.p_object).norm(), d.distance, 1e-9) << where;
          }
        }
      });
  EXPECT_GT(loose, 0);  // the tolerance prunes something
  EXPECT_GT(exact_below, 20);
}

TEST(ContactWorld, DistanceWithACutoffIsExactBelowItAndBoundedByItBeyond) {
  PRIMGRASP_REQUIRE_DATA(data);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> share(0.5, 1.5);
  int below = 0, beyond = 0, unresolved = 0;
  for_links_near_the_mug(
      data, 23, 60, [&](const ContactWorld& world, int l, double exact, const std::string& where) {
        if (!(exact > 0.0)) return;
        DistanceTolerance tolerance;
        tolerance.cutoff = share(rng) * exact;
        const LinkObjectDistance d = world.distance_to_object(l, tolerance);
        EXPECT_LE(d.lower, exact + 1e-12) << where;
        EXPECT_GE(d.distance, exact - 1e-12) << where;
        if (exact < tolerance.cutoff) {
          ++below;
          EXPECT_NEAR(d.distance, exact, 1e-12) << where;
          EXPECT_EQ(d.lower, d.distance) << where;
          EXPECT_NEAR((d.p_link - d.p_object).norm(), d.distance, 1e-9) << where;
        } else {
          ++beyond;
          EXPECT_GE(d.lower, tolerance.cutoff - 1e-12) << where;
          unresolved += d.distance > exact + 1e-9;
        }
      });
  EXPECT_GT(below, 100);
  EXPECT_GT(beyond, 100);
  EXPECT_GT(unresolved, 0);  // the cutoff spares work: some answers stop short
}

TEST(ContactWorld, PieceDistanceMatchesFclOnMultiPrimitiveObjects) {
  // Several pieces: the pieces skipped by their bounds never hold the nearest point.
  Object object = testing::object_of(Cylinder{{0, 0, 0.05}, {0, 0, 1}, 0.04, 0.1});
  object.primitives.push_back(Box{{0.06, 0, 0.05}, {0.03, 0.02, 0.05}});
  object.primitives.push_back(Sphere{{0, 0, 0.12}, 0.03});
  const GraspObject model(object);
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Spherical).dofs);
  std::mt19937_64 rng(12);
  FclComparison counts;
  for (int i = 0; i < 150; ++i) {
    ContactWorld world(model, hand);
    world.set_configuration(pose_near(rng, model.bounds(), 0.05), state);
    expect_matches_fcl(world, "pose " + std::to_string(i), counts);
  }
  EXPECT_GT(counts.positive, 600);
}

TEST(GraspObject, MeshesShareTheirTreesOnlyWhenEqual) {
  // GraspObjects of one mesh share its OBB trees (built once); a mesh with the same numbers
  // of vertices and triangles but other coordinates must get its own.
  PRIMGRASP_REQUIRE_DATA(data);
  const Object mug = testing::graspit_mug(data);
  Object larger = mug;
  larger.mesh->mesh = transformed(mug.mesh->mesh, Eigen::Isometry3d::Identity(), 1.25);
  const GraspObject first(mug), scaled(larger), again(mug);
  const HandCollisionModel hand(barrett());
  const HandState state = barrett().state_at(barrett().pregrasp(Pregrasp::Cylindrical).dofs);
  std::mt19937_64 rng(31);
  int compared = 0, differ = 0, touching = 0;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Isometry3d T = pose_near(rng, scaled.bounds(), 0.02);
    ContactWorld a(first, hand), b(scaled, hand), c(again, hand);
    a.set_configuration(T, state);
    b.set_configuration(T, state);
    c.set_configuration(T, state);
    for (int l = 0; l < static_cast<int>(barrett().links().size()); ++l) {
      const HandLink& link = barrett().links()[l];
      if (link.shapes.size() != 1 || link.shapes[0].type != LinkShape::Type::Box) continue;
      const std::string where = "pose " + std::to_string(i) + " link " + std::to_string(l);
      const double on_scaled = b.distance_to_object(l).distance;
      EXPECT_NEAR(on_scaled, exhaustive_box_mesh_distance(b, l), 1e-12) << where;
      EXPECT_EQ(c.distance_to_object(l).distance, a.distance_to_object(l).distance) << where;
      EXPECT_EQ(c.collides_with_object(l), a.collides_with_object(l)) << where;
      // Crossing the scaled mug's surface: its own collision tree sees it.
      if (on_scaled <= 0.0) {
        EXPECT_TRUE(b.collides_with_object(l)) << where;
        ++touching;
      }
      ++compared;
      differ += std::abs(on_scaled - a.distance_to_object(l).distance) > 1e-6;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(differ, compared / 2);  // the scaled mug is another body
  EXPECT_GT(touching, 0);
}

TEST(GraspObject, ObjectWithoutBodyIsRefused) {
  Object empty;
  empty.name = "nothing";
  try {
    GraspObject model(empty);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'nothing'"));
    EXPECT_THAT(e.what(), HasSubstr("neither primitives nor a mesh"));
  }
}

}  // namespace
}  // namespace primgrasp
