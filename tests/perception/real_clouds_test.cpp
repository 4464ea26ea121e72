// The real sensor clouds of ../shared/data/real (README there gives the expected figures).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <iostream>
#include <map>
#include <primgrasp/perception/perception.hpp>
#include <set>
#include <sstream>

#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

const char* type_of(const Primitive& p) {
  static const char* names[] = {"sphere", "cylinder", "cone", "box", "plane"};
  return names[p.index()];
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

// Extra request parameters from $PRIMGRASP_TEST_PARAMS ("a=1 b=2"), to explore settings.
PerceptionRequest test_request() {
  PerceptionRequest request;
  if (const char* env = std::getenv("PRIMGRASP_TEST_PARAMS")) {
    std::stringstream words(env);
    std::string word;
    while (words >> word) set_param(request, word);
  }
  return request;
}

const Cloud* g_cloud = nullptr;

void print(const PerceptionResult& result) {
  std::cout << "table " << result.table->normal.transpose() << " d " << result.table->offset
            << " inliers " << result.table_indices.size() << "\n";
  for (std::size_t i = 0; i < result.objects.size(); ++i) {
    const auto& object = result.objects[i];
    std::cout << "object " << i << ": " << object.indices.size() << " points\n";
    if (g_cloud) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double hmin = 1e9, hmax = -1e9;
      for (int k : object.indices) {
        const Eigen::Vector3d p = (*g_cloud)[k].getVector3fMap().cast<double>();
        mean += p;
        const double h = result.table->normal.dot(p) + result.table->offset;
        hmin = std::min(hmin, h);
        hmax = std::max(hmax, h);
      }
      mean /= object.indices.size();
      std::cout << "   centroid " << mean.transpose() << " height " << hmin << ".." << hmax << "\n";
    }
    for (const auto& d : object.primitives) {
      std::cout << "   " << type_of(d.primitive) << " inliers " << d.inliers;
      if (auto* c = std::get_if<Cylinder>(&d.primitive)) {
        std::cout << " r " << c->radius << " h " << c->height << " axis-table "
                  << angle_deg(c->axis, result.table->normal) << " deg";
      } else if (auto* s = std::get_if<Sphere>(&d.primitive)) {
        std::cout << " r " << s->radius;
      } else if (auto* k = std::get_if<Cone>(&d.primitive)) {
        std::cout << " half-angle " << k->half_angle * 180 / M_PI << " h " << k->height;
      } else if (auto* b = std::get_if<Box>(&d.primitive)) {
        std::cout << " size " << b->size.transpose();
      } else if (auto* p = std::get_if<PlanePatch>(&d.primitive)) {
        std::cout << " " << p->width << " x " << p->height;
      }
      std::cout << "\n";
    }
  }
  std::cout << "ms: table " << result.times.table_plane << " prism " << result.times.object_points
            << " clusters " << result.times.clusters << " normals " << result.times.object_normals
            << " shapes " << result.times.shapes << " total " << result.times.total << "\n";
}

TEST(RealClouds, MugIsOneCylinderStandingOnTheTable) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Cloud cloud = load_cloud(data / "real" / "table_scene_mug_stereo_textured.pcd");
  const PerceptionResult result = extract(cloud, test_request());
  g_cloud = &cloud;
  ASSERT_TRUE(result.table) << result.reason;
  print(result);
  // README: table about (0.016, -0.838, -0.546, 0.529)
  EXPECT_LT(angle_deg(result.table->normal, Eigen::Vector3d(0.016, -0.838, -0.546)), 2.0);
  EXPECT_NEAR(result.table->offset, 0.529, 0.01);
  ASSERT_EQ(result.objects.size(), 1u);
  ASSERT_FALSE(result.objects[0].primitives.empty());
  const auto* cylinder = std::get_if<Cylinder>(&result.objects[0].primitives[0].primitive);
  ASSERT_NE(cylinder, nullptr) << type_of(result.objects[0].primitives[0].primitive);
  EXPECT_GE(cylinder->radius, 0.036);
  EXPECT_LE(cylinder->radius, 0.042);
  EXPECT_LT(angle_deg(cylinder->axis, result.table->normal), 10.0);
}

// Ground-truth object id per cloud index (label / 10; 0 = NaN, <10 = table).
std::vector<int> object_labels(const std::filesystem::path& file) {
  pcl::PointCloud<pcl::PointXYZL> labelled;
  EXPECT_EQ(pcl::io::loadPCDFile(file.string(), labelled), 0);
  std::vector<int> ids(labelled.size());
  for (std::size_t i = 0; i < labelled.size(); ++i)
    ids[i] = static_cast<int>(labelled[i].label / 10);
  return ids;
}

double purity(const DetectedObject& object, const std::vector<int>& ids, int* majority) {
  std::map<int, int> counts;
  for (int index : object.indices) ++counts[ids[static_cast<std::size_t>(index)]];
  int best = 0;
  for (const auto& [id, count] : counts) {
    if (count > best) {
      best = count;
      *majority = id;
    }
  }
  return static_cast<double>(best) / static_cast<double>(object.indices.size());
}

TEST(RealClouds, MosdCylindersAreThreePureCylinders) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto file = data / "real" / "mosd_test36_cylinders.pcd";
  const PerceptionResult result = extract(load_cloud(file), test_request());
  ASSERT_TRUE(result.table) << result.reason;
  print(result);
  const auto ids = object_labels(file);
  ASSERT_EQ(result.objects.size(), 3u);
  const std::map<int, double> radius = {{2, 0.100}, {3, 0.054}, {4, 0.055}};  // README
  std::set<int> seen;
  for (const auto& object : result.objects) {
    int id = -1;
    EXPECT_GE(purity(object, ids, &id), 0.95);
    ASSERT_TRUE(radius.count(id)) << "object of label " << id;
    seen.insert(id);
    const Cylinder* best = nullptr;
    for (const auto& d : object.primitives) {
      if (const auto* c = std::get_if<Cylinder>(&d.primitive); c && !best) best = c;
    }
    ASSERT_NE(best, nullptr) << "no cylinder for label " << id;
    EXPECT_NEAR(best->radius, radius.at(id), 0.005) << "label " << id;
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST(RealClouds, MosdBoxesAreNotCylinders) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto file = data / "real" / "mosd_test12_boxes.pcd";
  const PerceptionResult result = extract(load_cloud(file), test_request());
  ASSERT_TRUE(result.table) << result.reason;
  print(result);
  ASSERT_EQ(result.objects.size(), 3u);
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    const auto& best = object.primitives[0].primitive;
    EXPECT_TRUE(std::holds_alternative<Box>(best) || std::holds_alternative<PlanePatch>(best))
        << type_of(best);
  }
}

}  // namespace
}  // namespace primgrasp::perception
