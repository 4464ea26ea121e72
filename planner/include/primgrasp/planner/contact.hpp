#pragma once
/// A point contact between a hand link and the object.
#include <Eigen/Core>
#include <string>

namespace primgrasp {

struct Contact {
  std::string link;                                    ///< the hand link's name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< on the object surface, object frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, out of the object surface
  double mu = 0.4;                                     ///< Coulomb friction at this contact
  /// Optional direction of the first edge of the linearised friction cone (object frame; any
  /// vector not parallel to `normal`, its tangential part is used). Zero (the default): the
  /// quality chooses one that moves with the grasp (see contact_wrenches()).
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
};

}  // namespace primgrasp
