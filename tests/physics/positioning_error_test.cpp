#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <primgrasp/physics/positioning_error.hpp>
#include <random>

namespace primgrasp {
namespace {

PlannedGrasp random_grasp(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  PlannedGrasp g;
  g.pose.linear() =
      Eigen::AngleAxisd(3.0 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized())
          .toRotationMatrix();
  g.pose.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
  g.approach = g.pose.linear().col(2);
  return g;
}

TEST(SampledPositioningError, MovesByExactlyTheDistanceAndAngleInDirectionsCoveringTheSphere) {
  std::mt19937_64 rng(21);
  const PositioningError error{0.005, 2.0 * M_PI / 180.0};
  Eigen::Vector3d mean_direction = Eigen::Vector3d::Zero();
  const int n = 400;
  for (int sample = 0; sample < n; ++sample) {
    const PlannedGrasp g = random_grasp(rng);
    const PlannedGrasp e = with_sampled_positioning_error(g, error, rng());
    const Eigen::Vector3d offset = e.pose.translation() - g.pose.translation();
    EXPECT_NEAR(offset.norm(), 0.005, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(e.pose.linear() * g.pose.linear().transpose()).angle(),
                error.angle, 1e-9);
    EXPECT_NEAR((e.approach - e.pose.linear().col(2)).norm(), 0.0, 1e-12);
    mean_direction += offset.normalized() / n;
  }
  // Uniform directions: each mean coordinate has standard deviation 1/sqrt(3 n) = 0.029.
  EXPECT_LT(mean_direction.norm(), 0.15);
}

TEST(SampledPositioningError, SameSeedSameGraspOtherSeedOtherGrasp) {
  std::mt19937_64 rng(22);
  const PlannedGrasp g = random_grasp(rng);
  const PositioningError error;
  const PlannedGrasp a = with_sampled_positioning_error(g, error, 7);
  EXPECT_TRUE(a.pose.matrix() == with_sampled_positioning_error(g, error, 7).pose.matrix());
  EXPECT_FALSE(a.pose.matrix() == with_sampled_positioning_error(g, error, 8).pose.matrix());
}

}  // namespace
}  // namespace primgrasp
