#pragma once
/// A point contact between a hand link and the object.
#include <Eigen/Core>
#include <string>

namespace primgrasp {

struct Contact {
  std::string link;                                   ///< the hand link's name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the object surface, object frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, out of the object surface
  double mu = 0.4;                                    ///< Coulomb friction at this contact
};

}  // namespace primgrasp
