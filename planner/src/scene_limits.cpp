#include "scene_limits.hpp"

#include <algorithm>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/limits.hpp>
#include <primgrasp/objects/primitives.hpp>
#include <sstream>
#include <string>

namespace primgrasp::planner_detail {

void check_object_limits(const Object& object, std::size_t index) {
  const std::string where = "object " + std::to_string(index) + " '" + object.name + "'";
  if (object.primitives.size() > static_cast<std::size_t>(kMaxPrimitivesPerObject))
    throw InputError(where + ": " + std::to_string(object.primitives.size()) +
                     " primitives, more than the limit of 256 per object");
  Eigen::AlignedBox3d box;
  for (const Primitive& p : object.primitives) box.extend(bounding_box(p));
  if (object.mesh)
    for (const Eigen::Vector3d& v : object.mesh->mesh.vertices)
      box.extend(v);          // already in the object frame
  if (box.isEmpty()) return;  // nothing to grasp: plan() reports it as such
  const double reach = std::max(box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff());
  const double extent = box.sizes().maxCoeff();
  std::ostringstream problem;
  if (!(reach <= kMaxSceneExtent))
    problem << "reaches " << reach << " m from the origin, beyond the limit of 1000 m";
  else if (!(extent >= kMinObjectExtent))
    problem << "spans " << extent << " m, below the smallest graspable 1e-06 m";
  else
    return;
  throw InputError(where + ": " + problem.str() + " (check --units)");
}

}  // namespace primgrasp::planner_detail
