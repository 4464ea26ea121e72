#pragma once
// Private: the collision shapes of a link as one triangle mesh in the link frame (for FCL).
#include <primgrasp/hands/hand_model.hpp>
#include <vector>

namespace primgrasp {

/// The union (not boolean) of all shapes, each closed and outward oriented.
TriangleMesh link_mesh(const std::vector<LinkShape>& shapes);

}  // namespace primgrasp
