#include <algorithm>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/format_number.hpp>
#include <primgrasp/objects/mass_properties.hpp>

namespace primgrasp {

MassProperties mass_properties(const TriangleMesh& mesh) {
  if (mesh.empty()) throw InputError("mass properties: the mesh has no triangles");
  // Divergence theorem: the solid is the signed sum of the tetrahedra (ref, a, b, c); a point
  // on the mesh as ref keeps the sum well conditioned far from the origin.
  const Eigen::Vector3d ref = mesh.vertices[mesh.triangles.front()[0]];
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum of 6 V_i * (centroid_i - ref) * 4
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref;
    const Eigen::Vector3d b = mesh.vertices[t[1]] - ref;
    const Eigen::Vector3d c = mesh.vertices[t[2]] - ref;
    const double six_v = a.dot(b.cross(c));
    six_volume += six_v;
    moment += six_v * (a + b + c);  // tetra centroid relative to ref = (a + b + c) / 4
  }
  if (!(six_volume > 0.0))
    throw InputError("mass properties: the mesh encloses no positive volume (signed volume " +
                     format_number(six_volume / 6.0) + " m^3): it is open or oriented inwards");
  MassProperties mp;
  mp.volume = six_volume / 6.0;
  mp.center_of_mass = ref + moment / (4.0 * six_volume);
  // The farthest point of a triangle mesh from any point is one of its vertices.
  for (const Eigen::Vector3d& v : mesh.vertices)
    mp.max_radius = std::max(mp.max_radius, (v - mp.center_of_mass).norm());
  return mp;
}

}  // namespace primgrasp
