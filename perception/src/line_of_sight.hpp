#pragma once
/// Whether a place is hidden from the camera by observed points: the test behind keeping an
/// occluded object that looks afloat and behind joining the parts of an object that a nearer
/// one cuts in two.
#include <Eigen/Core>
#include <primgrasp/perception/cloud.hpp>
#include <vector>

namespace primgrasp::perception {

/// True when one of the points `occluders` of `cloud` lies between `viewpoint` and `target`
/// within 1.5 deg of the line of sight (about 2.6 cm across at 1 m: a few Kinect pixels and
/// the gaps of its depth edges).
bool hidden_by(const Cloud& cloud, const std::vector<int>& occluders,
               const Eigen::Vector3d& viewpoint, const Eigen::Vector3d& target);

}  // namespace primgrasp::perception
