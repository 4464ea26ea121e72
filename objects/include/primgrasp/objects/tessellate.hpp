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
  /// Most segments around any circle (a sphere: around its equator), so that any radius ends
  /// in bounded time and memory. Beyond it max_chord_error is not held: at the default chord
  /// error a cylinder reaches 1024 segments at about 78 m radius, a sphere at about 36 m.
  int max_segments = 1024;
};

/// A closed, consistently oriented (outward) 2-manifold mesh of the primitive's solid;
/// a plane patch gives its slab (see kPlanePatchThickness). Throws InputError on an invalid
/// primitive or request.
TriangleMesh tessellate(const Primitive& primitive, const TessellationRequest& request = {});

}  // namespace primgrasp
