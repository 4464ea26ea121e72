#pragma once
/// Primitives as closed triangle meshes.
#include <primgrasp/objects/primitives.hpp>
#include <primgrasp/objects/triangle_mesh.hpp>

namespace primgrasp {

/// Resolution of a tessellation.
struct TessellationRequest {
  /// Largest distance between the mesh and the analytic surface (m). The default keeps the
  /// volume within 0.5 % of the analytic one for primitives from 1 cm to 0.5 m across.
  double max_chord_error = 2e-4;
  /// Fewest segments around any circle, however coarse max_chord_error allows.
  int min_segments = 16;
};

/// A closed, consistently oriented (outward) 2-manifold mesh of the primitive's solid;
/// a plane patch gives its slab (see kPlanePatchThickness). Throws InputError on an invalid
/// primitive or request.
TriangleMesh tessellate(const Primitive& primitive, const TessellationRequest& request = {});

}  // namespace primgrasp
