// Segmentation and primitives on the real labelled clouds of ../shared/data (mOSD): the
// figures their READMEs give. Skipped without PRIMGRASP_DATA.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <primgrasp/perception/perception.hpp>

#include "support/test_data.hpp"

namespace primgrasp::perception {
namespace {

PerceptionRequest two_threads() {
  PerceptionRequest request;
  request.threads = 2;
  return request;
}

Eigen::Vector3d at(const Cloud& cloud, int i) {
  return cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
}

// The largest distance between two of the object's points along the table-frame axes x, y
// (horizontal, any pair orthogonal to the normal) and z (up), as a box diagonal.
double points_diagonal(const Cloud& cloud, const std::vector<int>& indices, const Table& table) {
  const Eigen::Vector3d z = table.normal.normalized(), x = z.unitOrthogonal(), y = z.cross(x);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e9), high = -low;
  for (int i : indices) {
    const Eigen::Vector3d p = at(cloud, i);
    const Eigen::Vector3d q(x.dot(p), y.dot(p), z.dot(p));
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  return (high - low).norm();
}

TEST(RealSegmentation, MosdTest12EveryBoxIsABoxWithTheReadmesHeightAndSeenWidth) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Cloud cloud = load_cloud(data / "real" / "mosd_test12_boxes.pcd");
  const auto result = extract(cloud, two_threads());
  ASSERT_TRUE(result.table);
  ASSERT_EQ(result.objects.size(), 3u);
  // README: height above the table; the longer side of the seen points' rectangle.
  const std::vector<std::pair<double, double>> readme = {
      {0.268, 0.204}, {0.267, 0.199}, {0.246, 0.138}};
  std::vector<std::pair<double, double>> found;  // height, seen width
  for (const auto& object : result.objects) {
    ASSERT_FALSE(object.primitives.empty());
    const auto* box = std::get_if<Box>(&object.primitives[0].primitive);
    ASSERT_NE(box, nullptr) << "a box of mosd_test12 is a box";
    const Eigen::Matrix3d axes = box->orientation.toRotationMatrix();
    Eigen::Index up = 0;
    (axes.transpose() * result.table->normal).cwiseAbs().maxCoeff(&up);
    double width = 0.0;
    for (Eigen::Index k = 0; k < 3; ++k) {
      if (k != up) width = std::max(width, box->size(k));
    }
    found.emplace_back(box->size(up), width);
  }
  // The README's boxes matched to the found ones so that the largest error is smallest.
  std::vector<std::size_t> order = {0, 1, 2}, best_order = order;
  double best = 1e9;
  do {
    double worst = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      worst = std::max({worst, std::abs(found[k].first - readme[order[k]].first),
                        std::abs(found[k].second - readme[order[k]].second)});
    }
    if (worst < best) best = worst, best_order = order;
  } while (std::next_permutation(order.begin(), order.end()));
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(found[k].first, readme[best_order[k]].first, 0.01) << "height of box " << k;
    EXPECT_NEAR(found[k].second, readme[best_order[k]].second, 0.01) << "width of box " << k;
  }
}

TEST(RealSegmentation, MosdTest36HasNoPrimitiveLargerThanItsPoints) {
  PRIMGRASP_REQUIRE_DATA(data);
  const Cloud cloud = load_cloud(data / "real" / "mosd_test36_cylinders.pcd");
  const auto result = extract(cloud, two_threads());
  ASSERT_TRUE(result.table);
  ASSERT_EQ(result.objects.size(), 3u);
  std::vector<double> radii;
  for (const auto& object : result.objects) {
    const double diagonal = points_diagonal(cloud, object.indices, *result.table);
    ASSERT_FALSE(object.primitives.empty());
    for (const auto& detected : object.primitives) {
      if (const auto* s = std::get_if<Sphere>(&detected.primitive)) {
        EXPECT_LE(2.0 * s->radius, diagonal) << "a phantom sphere";
      }
      if (const auto* c = std::get_if<Cylinder>(&detected.primitive)) {
        EXPECT_LE(2.0 * c->radius, diagonal) << "a phantom cylinder";
      }
    }
    const auto* cylinder = std::get_if<Cylinder>(&object.primitives[0].primitive);
    ASSERT_NE(cylinder, nullptr) << "every object of mosd_test36 is a can";
    radii.push_back(cylinder->radius);
  }
  std::sort(radii.begin(), radii.end());
  EXPECT_NEAR(radii[0], 0.054, 0.005);  // README: 0.054 (red lid), 0.055 (dark), 0.100 (tin)
  EXPECT_NEAR(radii[1], 0.055, 0.005);
  EXPECT_NEAR(radii[2], 0.100, 0.005);
}

// Per labelled object of a mOSD learn cloud (label / 10), the best intersection-over-union of
// its points with one of the objects perception reports; `reported` gets their number.
std::map<std::uint32_t, double> best_iou_per_label(const std::filesystem::path& file,
                                                   std::size_t& reported) {
  pcl::PointCloud<pcl::PointXYZRGBL> labelled;
  EXPECT_EQ(pcl::io::loadPCDFile(file.string(), labelled), 0) << file;
  std::map<std::uint32_t, std::vector<int>> truth;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    if (labelled[i].label >= 20) truth[labelled[i].label / 10].push_back(static_cast<int>(i));
  }
  const auto result = extract(load_cloud(file), two_threads());
  reported = result.objects.size();
  std::map<std::uint32_t, double> best;
  for (const auto& [id, points] : truth) {
    best[id] = 0.0;
    for (const auto& object : result.objects) {
      std::vector<int> common;
      std::set_intersection(points.begin(), points.end(), object.indices.begin(),
                            object.indices.end(), std::back_inserter(common));
      best[id] =
          std::max(best[id], double(common.size()) /
                                 double(points.size() + object.indices.size() - common.size()));
    }
  }
  return best;
}

// Expects perception to report `objects` objects on the mOSD learn cloud `scene`, each labelled
// object found by one of them (intersection-over-union >= 0.5).
void expect_every_labelled_object_found(const std::filesystem::path& data, const char* scene,
                                        std::size_t objects) {
  std::size_t reported = 0;
  const auto best = best_iou_per_label(data / "mosd_learn" / scene, reported);
  EXPECT_EQ(best.size(), objects) << scene << ": labelled objects";
  EXPECT_EQ(reported, objects) << scene << ": reported objects";
  for (const auto& [id, iou] : best)
    EXPECT_GE(iou, 0.5) << scene << ": labelled object " << id << ": best intersection-over-union";
}

// learn42: a can standing on a round tin; the thesis's clusters made them one object.
TEST(RealSegmentation, MosdLearnCanStandingOnATinIsTwoObjectsMatchingTheLabels) {
  PRIMGRASP_REQUIRE_DATA(data);
  expect_every_labelled_object_found(data, "learn42.pcd", 2);
}

// learn37: a large pot with handles beside a lying can and a bowl. The pot's rim leaves its
// inside and its outside as two Euclidean clusters; they lie on one upright circle and are one
// object.
TEST(RealSegmentation, MosdLearnPotInsideAndOutsideAreOneObject) {
  PRIMGRASP_REQUIRE_DATA(data);
  expect_every_labelled_object_found(data, "learn37.pcd", 3);
}

// learn31: a box behind an upright can, seen left and right of it (two Euclidean clusters);
// learn30: a lying can behind a box, likewise. Each is one object.
TEST(RealSegmentation, MosdLearnObjectsSeenInTwoPartsBehindAnotherAreOneObject) {
  PRIMGRASP_REQUIRE_DATA(data);
  expect_every_labelled_object_found(data, "learn30.pcd", 2);
  expect_every_labelled_object_found(data, "learn31.pcd", 2);
}

// learn41: a tin stacked on a wider tin. The upper tin hides most of the lower tin's lid; the
// seen crescent is the lower tin's cap, not a plane of its own (a plane there was planned as a
// separate slab, and with the observed points as obstacles the tin got no grasp).
TEST(RealSegmentation, MosdLearnLidHalfHiddenByAStackedTinIsTheLowerTinsCap) {
  PRIMGRASP_REQUIRE_DATA(data);
  const auto file = data / "mosd_learn" / "learn41.pcd";
  pcl::PointCloud<pcl::PointXYZRGBL> labelled;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), labelled), 0) << file;
  const auto result = extract(load_cloud(file), two_threads());
  ASSERT_TRUE(result.table);
  // The object holding most of the lower tin's points (label 2x).
  const DetectedObject* lower = nullptr;
  std::size_t most = 0;
  for (const auto& object : result.objects) {
    std::size_t held = 0;
    for (int i : object.indices) held += labelled[static_cast<std::size_t>(i)].label / 10 == 2;
    if (held > most) {
      most = held;
      lower = &object;
    }
  }
  ASSERT_NE(lower, nullptr);
  ASSERT_EQ(lower->primitives.size(), 1u) << "the lid stayed a separate primitive";
  const auto* can = std::get_if<Cylinder>(&lower->primitives[0].primitive);
  ASSERT_NE(can, nullptr);
  EXPECT_GT(std::abs(can->axis.dot(result.table->normal)), std::cos(0.1));
  // The cylinder reaches the lid (0.069 m up in the labels) and the table.
  const double top =
      std::abs(result.table->normal.dot(can->center) + result.table->offset) + 0.5 * can->height;
  EXPECT_NEAR(top, 0.069, 0.005);
  EXPECT_NEAR(can->height, 0.069, 0.008);
}

}  // namespace
}  // namespace primgrasp::perception
