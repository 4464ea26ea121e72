// White box: the 4-ary float tree of ContactWorld's mesh descent (planner/src/mesh_hierarchy,
// quad_box_gaps). Its float node bounds, less their margin, never exceed the double bounds nor
// the true box-box distance, at any scale and far from the origin; the tree holds FCL's boxes
// and every triangle once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "box_triangle_distance.hpp"
#include "mesh_tree_cache.hpp"
#include "quad_box_gaps.hpp"

namespace primgrasp {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

/// A soup of `count` random triangles of about `size` m around `centre`.
TriangleMesh random_mesh(std::mt19937_64& rng, const Eigen::Vector3d& centre, double size,
                         int count) {
  std::uniform_real_distribution<double> u(-size, size);
  std::uniform_real_distribution<double> edge(-0.1 * size, 0.1 * size);
  TriangleMesh mesh;
  for (int t = 0; t < count; ++t) {
    const Eigen::Vector3d a = centre + Eigen::Vector3d(u(rng), u(rng), u(rng));
    mesh.vertices.push_back(a);
    for (int k = 0; k < 2; ++k)
      mesh.vertices.push_back(a + Eigen::Vector3d(edge(rng), edge(rng), edge(rng)));
    mesh.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  return mesh;
}

MeshHierarchy::Node node_of(const fcl::OBBd& obb) {
  MeshHierarchy::Node n;
  n.centre = obb.To;
  n.radius = obb.extent.norm();
  n.axes = obb.axis;
  n.half = obb.extent;
  return n;
}

/// Per quad and lane, FCL's node in that slot (-1: empty), found as the tree was built.
void slot_nodes(const fcl::BVHModel<fcl::OBBd>& bvh, const MeshHierarchy& tree, int fcl_node,
                int quad, std::vector<std::array<int, 4>>& out) {
  const fcl::BVNode<fcl::OBBd>& p = bvh.getBV(fcl_node);
  std::vector<int> slots;
  for (const int child : {p.leftChild(), p.rightChild()}) {
    const fcl::BVNode<fcl::OBBd>& c = bvh.getBV(child);
    if (c.isLeaf()) {
      slots.push_back(child);
    } else {
      slots.push_back(c.leftChild());
      slots.push_back(c.rightChild());
    }
  }
  out[quad] = {-1, -1, -1, -1};
  for (size_t lane = 0; lane < slots.size(); ++lane) {
    out[quad][lane] = slots[lane];
    const int below = tree.below[quad][lane];
    if (below >= 0) slot_nodes(bvh, tree, slots[lane], below, out);
  }
}

/// The exact distance between the box [-half, half] (frame: rotation_t rows, centre) and
/// `node`'s box: 0 when they meet, else the least distance from the first box to the twelve
/// triangles of the node box's faces (two disjoint boxes are nearest at the second's surface).
double box_box_distance(const Eigen::Matrix3d& rotation_t, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& half, const MeshHierarchy::Node& node) {
  // One box's centre inside the other: they meet (and no face of the outer one need).
  const Eigen::Vector3d in_node = node.axes.transpose() * (centre - node.centre);
  const Eigen::Vector3d in_box = rotation_t * (node.centre - centre);
  if ((in_node.cwiseAbs() - node.half).maxCoeff() <= 0.0 ||
      (in_box.cwiseAbs() - half).maxCoeff() <= 0.0)
    return 0.0;
  Eigen::Vector3d corner[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    corner[i] = rotation_t * (node.centre + node.axes * s.cwiseProduct(node.half) - centre);
  }
  // The six faces as corner quadruples (bit k of the index fixed), each two triangles.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      int face[4], n = 0;
      for (int i = 0; i < 8; ++i)
        if (((i >> k) & 1) == side) face[n++] = i;
      // Corners in cycle order: the two free bits as 00, 01, 11, 10.
      const Eigen::Vector3d &a = corner[face[0]], &b = corner[face[1]], &c = corner[face[3]],
                            &d = corner[face[2]];
      best = std::min(best, box_triangle_distance(half, a, b, c).distance);
      best = std::min(best, box_triangle_distance(half, a, c, d).distance);
    }
  return best;
}

TEST(MeshHierarchy, HoldsEveryTriangleOnceAndFclsBoxesInItsSlots) {
  std::mt19937_64 rng(5);
  for (const int count : {1, 2, 3, 7, 40, 300}) {
    const TriangleMesh mesh = random_mesh(rng, Eigen::Vector3d(0.3, -0.2, 0.1), 0.1, count);
    const auto bvh = make_bvh<fcl::OBBd>(mesh);
    const MeshHierarchy tree(*bvh);
    const std::string where = std::to_string(count) + " triangles";
    EXPECT_EQ(tree.origin, bvh->getBV(0).bv.To) << where;
    std::vector<int> seen(count, 0);
    if (tree.root_below < 0) {
      ASSERT_EQ(count, 1) << where;
      ++seen[-tree.root_below - 1];
    } else {
      std::vector<std::array<int, 4>> nodes(tree.quads.size());
      slot_nodes(*bvh, tree, 0, tree.root_below, nodes);
      for (size_t q = 0; q < tree.quads.size(); ++q) {
        int slots = 0;
        for (int lane = 0; lane < 4; ++lane) {
          const int below = tree.below[q][lane];
          const MeshHierarchy::Quad& quad = tree.quads[q];
          if (nodes[q][lane] < 0) {
            EXPECT_EQ(below, MeshHierarchy::kEmpty) << where;
            EXPECT_EQ(quad.radius[lane], -std::numeric_limits<float>::infinity()) << where;
            continue;
          }
          ++slots;
          const fcl::BVNode<fcl::OBBd>& node = bvh->getBV(nodes[q][lane]);
          if (node.isLeaf()) {
            ASSERT_LT(below, 0) << where;
            ++seen[-below - 1];
            EXPECT_EQ(-below - 1, node.primitiveId()) << where;
          }
          for (int m = 0; m < 3; ++m) {
            EXPECT_EQ(quad.centre[m][lane], static_cast<float>(node.bv.To[m] - tree.origin[m]));
            EXPECT_EQ(quad.half[m][lane], static_cast<float>(node.bv.extent[m]));
            EXPECT_LE(std::abs(node.bv.To[m] - tree.origin[m]), tree.max_centre);
            for (int k = 0; k < 3; ++k)
              EXPECT_EQ(quad.axes[3 * m + k][lane], static_cast<float>(node.bv.axis(m, k)));
          }
          EXPECT_LE(node.bv.extent.norm(), tree.max_radius);
        }
        EXPECT_GE(slots, 2) << where;
      }
    }
    for (int t = 0; t < count; ++t) EXPECT_EQ(seen[t], 1) << where << " triangle " << t;
    for (int t = 0; t < count; ++t)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(tree.triangles[t].v[k], mesh.vertices[mesh.triangles[t][k]]) << where;
  }
}

TEST(QuadBoxGaps, FloatBoundsLessTheMarginNeverExceedTheDoubleOnesNorTheDistance) {
  std::mt19937_64 rng(23);
  int compared = 0, positive = 0, tight = 0;
  // Meshes at the origin and far from it, of a few sizes; boxes of links' sizes to meshes'.
  for (const double offset : {0.0, 3.0, 250.0})
    for (const double size : {0.02, 0.2, 2.0}) {
      const Eigen::Vector3d centre = offset * Eigen::Vector3d(1.0, -0.6, 0.3);
      const TriangleMesh mesh = random_mesh(rng, centre, size, 60);
      const auto bvh = make_bvh<fcl::OBBd>(mesh);
      const MeshHierarchy tree(*bvh);
      std::vector<std::array<int, 4>> nodes(tree.quads.size());
      slot_nodes(*bvh, tree, 0, tree.root_below, nodes);
      std::uniform_real_distribution<double> spread(-2.0 * size, 2.0 * size);
      std::uniform_real_distribution<double> extent(0.01 * size, 0.5 * size);
      for (int i = 0; i < 40; ++i) {
        const Eigen::Matrix3d rotation_t = random_rotation(rng).transpose();
        const Eigen::Vector3d box_centre =
            centre + Eigen::Vector3d(spread(rng), spread(rng), spread(rng));
        const Eigen::Vector3d half(extent(rng), extent(rng), extent(rng));
        const QuadBoxQuery query(tree, rotation_t, box_centre, half);
        EXPECT_GT(query.margin, 0.0);
        for (size_t q = 0; q < tree.quads.size(); ++q) {
          alignas(16) float gaps[4];
          quad_box_gaps(query, tree.quads[q]).store(gaps);
          for (int lane = 0; lane < 4; ++lane) {
            if (nodes[q][lane] < 0) {
              EXPECT_EQ(gaps[lane], std::numeric_limits<float>::infinity());
              continue;
            }
            const MeshHierarchy::Node node = node_of(bvh->getBV(nodes[q][lane]).bv);
            const double exact = node_box_gap(rotation_t, box_centre, half, node);
            const double distance = box_box_distance(rotation_t, box_centre, half, node);
            const double lower = static_cast<double>(gaps[lane]) - query.margin;
            // The double values carry rounding of their own: a few ulps of the magnitudes.
            const double slack = 1e-14 * (offset + 4.0 * size);
            const std::string where = "offset " + std::to_string(offset) + " size " +
                                      std::to_string(size) + " box " + std::to_string(i);
            EXPECT_LE(lower, exact + slack) << where;
            EXPECT_LE(lower, distance + slack) << where;
            EXPECT_LE(exact, distance + slack) << where;
            // The margin is over twice the rounding: the float value within half of it.
            EXPECT_LE(std::abs(gaps[lane] - exact), 0.5 * query.margin) << where;
            ++compared;
            positive += distance > 0.0;
            tight += exact > 0.5 * distance;
          }
        }
      }
    }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(positive, compared / 2);
  EXPECT_GT(tight, positive / 2);  // the bounds are worth testing against
}

TEST(QuadBoxGaps, PruneBitsAreTheLeastMultipleOfFourAtOrAboveTheThreshold) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-12.0, 2.0);
  auto value = [](std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof(f));
    return static_cast<double>(f);
  };
  for (int i = 0; i < 2000; ++i) {
    const double threshold = std::pow(10.0, u(rng)), margin = 1e-6 * std::pow(10.0, u(rng));
    const std::uint32_t bits = prune_bits(threshold, margin);
    EXPECT_EQ(bits % 4, 0u);
    EXPECT_GE(value(bits), threshold + margin);
    // The multiple of 4 below is a float under it.
    EXPECT_LT(value(bits - 4), threshold + margin);
  }
  const std::uint32_t inf = prune_bits(std::numeric_limits<double>::infinity(), 1e-6);
  EXPECT_EQ(value(inf), std::numeric_limits<double>::infinity());
  EXPECT_EQ(prune_bits(-1.0, 0.5), 0u);  // below zero: nothing passes (keys are >= +0)
}

TEST(QuadBoxGaps, SortedKeysOrderTheLanesAsTheirValuesAndNeverExceedThem) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    // Some equal values and a subnormal among them.
    alignas(16) float v[4] = {u(rng), u(rng), u(rng), u(rng) * 1e-39f};
    if (i % 3 == 0) v[2] = v[0];
    std::uint32_t keys[4];
    Float4::load(v).store_sorted_keys(keys);
    int seen[4] = {0, 0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t lane = keys[k] & 3u;
      ++seen[lane];
      const std::uint32_t bits = keys[k] & ~3u;
      float f;
      std::memcpy(&f, &bits, sizeof(f));
      EXPECT_LE(f, std::max(v[lane], 0.0f));
      EXPECT_GE(f, 0.0f);
      if (k > 0) {
        EXPECT_LT(keys[k - 1], keys[k]);
        // In the values' order but within the two bits dropped.
        const float before = std::max(v[keys[k - 1] & 3u], 0.0f), here = std::max(v[lane], 0.0f);
        if (before > here) {
          EXPECT_EQ(keys[k - 1] & ~3u, bits);
        }
      }
    }
    for (int lane = 0; lane < 4; ++lane) EXPECT_EQ(seen[lane], 1);
  }
}

}  // namespace
}  // namespace primgrasp
