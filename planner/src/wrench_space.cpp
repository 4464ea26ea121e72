#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "expanding_polytope.hpp"
#include "min_norm_point.hpp"

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

namespace primgrasp {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

void check_request(const WrenchSpaceRequest& request) {
  if (request.cone_edges < 3) {
    throw InputError("grasp quality: cone_edges: must be at least 3, got " +
                     std::to_string(request.cone_edges));
  }
  if (!std::isfinite(request.max_radius) || request.max_radius <= 0.0) {
    throw InputError("grasp quality: max_radius: must be positive and finite, got " +
                     std::to_string(request.max_radius));
  }
  if (!request.center_of_mass.allFinite()) {
    throw InputError("grasp quality: center_of_mass: must be finite, got " +
                     vector_text(request.center_of_mass));
  }
}

void check_contact(const Contact& contact, std::size_t index) {
  const std::string where = "grasp quality: contacts[" + std::to_string(index) + "].";
  if (!std::isfinite(contact.mu) || contact.mu < 0.0) {
    throw InputError(where + "mu: must be finite and >= 0, got " + std::to_string(contact.mu));
  }
  if (!contact.position.allFinite()) {
    throw InputError(where + "position: must be finite, got " + vector_text(contact.position));
  }
  if (!contact.normal.allFinite() || contact.normal.norm() < 1e-12) {
    throw InputError(where + "normal: must be finite and non-zero, got " +
                     vector_text(contact.normal));
  }
  if (!contact.tangent.allFinite()) {
    throw InputError(where + "tangent: must be finite, got " + vector_text(contact.tangent));
  }
}

/// The part of `v` perpendicular to the unit `n`, normalised; zero when that part is shorter
/// than `min_length`.
Eigen::Vector3d tangential_direction(const Eigen::Vector3d& v, const Eigen::Vector3d& n,
                                     double min_length) {
  const Eigen::Vector3d t = v - v.dot(n) * n;
  const double length = t.norm();
  return length > min_length ? Eigen::Vector3d(t / length) : Eigen::Vector3d::Zero();
}

/// First edge direction of contact i's cone, in the order documented in the header.
Eigen::Vector3d first_tangent(const std::vector<Contact>& contacts, std::size_t i,
                              const Eigen::Vector3d& n, const WrenchSpaceRequest& request) {
  // A direction counts as parallel to n when its tangential part is below 1e-6 of the
  // object's size (rho); far above roundoff, far below any real lever arm.
  const double min_length = 1e-6 * request.max_radius;
  Eigen::Vector3d t = tangential_direction(contacts[i].tangent, n, 1e-9);
  if (!t.isZero()) return t;
  t = tangential_direction(contacts[i].position - request.center_of_mass, n, min_length);
  if (!t.isZero()) return t;
  for (std::size_t step = 1; step < contacts.size(); ++step) {
    const Contact& other = contacts[(i + step) % contacts.size()];
    t = tangential_direction(other.position - contacts[i].position, n, min_length);
    if (!t.isZero()) return t;
  }
  Eigen::Index least_aligned = 0;
  n.cwiseAbs().minCoeff(&least_aligned);
  return tangential_direction(Eigen::Vector3d::Unit(least_aligned), n, 0.0);
}

/// Closes a C stream when it goes out of scope.
struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

/// Whether the centred wrenches span all 6 dimensions (smallest singular value above 1e-9
/// of the largest): qhull needs a full-dimensional initial simplex, and a thinner set has an
/// epsilon of the order of roundoff anyway.
bool spans_six_dimensions(const Wrenches& wrenches) {
  const Wrench mean = wrenches.rowwise().mean();
  const Eigen::Matrix<double, Eigen::Dynamic, 6> centred = (wrenches.colwise() - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(centred);
  const auto& singular = svd.singularValues();  // descending
  return singular(0) > 0.0 && singular(5) > 1e-9 * singular(0);
}

}  // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceRequest& request) {
  check_request(request);
  for (std::size_t i = 0; i < contacts.size(); ++i) check_contact(contacts[i], i);

  const int edges = request.cone_edges;
  Wrenches wrenches(6, static_cast<Eigen::Index>(contacts.size()) * edges);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& contact = contacts[i];
    const Eigen::Vector3d n = contact.normal.normalized();
    const Eigen::Vector3d t1 = first_tangent(contacts, i, n, request);
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d lever = (contact.position - request.center_of_mass) / request.max_radius;
    for (int k = 0; k < edges; ++k) {
      const double angle = 2.0 * M_PI * k / edges;
      // Unit normal force into the object plus the friction edge (GraspIt!'s cone).
      const Eigen::Vector3d force = -n + contact.mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
      const Eigen::Index column = static_cast<Eigen::Index>(i) * edges + k;
      wrenches.col(column).head<3>() = force;
      wrenches.col(column).tail<3>() = lever.cross(force);
    }
  }
  return wrenches;
}

GraspQuality wrench_hull_quality(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches,
                                 const WrenchSpaceRequest& request) {
  GraspQuality quality;
  if (wrenches.cols() < 7 || !wrenches.allFinite() || !spans_six_dimensions(wrenches)) {
    return quality;
  }

  // qhull reads (and with some options rewrites) the coordinates: give it its own copy.
  std::vector<coordT> points(wrenches.data(), wrenches.data() + wrenches.size());

  // qhull reports to a FILE*; a null one means stderr. An in-memory stream per call swallows
  // its messages without a shared file or lock. Messages beyond the buffer are dropped.
  char messages[1024];
  const std::unique_ptr<std::FILE, FileCloser> sink(fmemopen(messages, sizeof messages, "w"));
  if (!sink) return quality;

  // One qhull instance per call (reentrant libqhull_r): no global state, no lock.
  const auto qh_storage = std::make_unique<qhT>();
  qhT* qh = qh_storage.get();
  QHULL_LIB_CHECK
  qh_zero(qh, sink.get());
  // "FA": compute area and volume (qh->totvol). The 6-D defaults apply: 'Qx' exact merges,
  // 'C-0' roundoff merging, which keep the hull deterministic (no joggle).
  char options[] = "qhull FA";
  const int exit_code = qh_new_qhull(qh, 6, static_cast<int>(wrenches.cols()), points.data(), False,
                                     options, nullptr, sink.get());
  if (exit_code == 0) {
    double largest_offset = -std::numeric_limits<double>::infinity();
    const coordT* nearest_normal = nullptr;
    facetT* facet = nullptr;
    FORALLfacets {
      // qhull's facet normals are unit and outward; a point x is inside when
      // normal . x + offset < 0, so the origin's signed distance is the offset.
      if (facet->offset > largest_offset) {
        largest_offset = facet->offset;
        nearest_normal = facet->normal;
      }
    }
    if (nearest_normal != nullptr) {
      quality.nearest_facet_normal = Eigen::Map<const Wrench>(nearest_normal);
      quality.volume = qh->hasAreaVolume ? qh->totvol : 0.0;
      quality.force_closure = largest_offset < -request.force_closure_margin;
      quality.epsilon = quality.force_closure ? -largest_offset : 0.0;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_blocks = 0;
  int long_bytes = 0;
  qh_memfreeshort(qh, &long_blocks, &long_bytes);
  return quality;
}

double wrench_hull_distance(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches) {
  return detail::min_norm_distance(wrenches);
}

namespace {

bool outside(const Wrenches& wrenches) {
  if (wrenches.cols() < 7 || !wrenches.allFinite() || !spans_six_dimensions(wrenches)) {
    return true;
  }
  const double scale = std::sqrt(wrenches.colwise().squaredNorm().maxCoeff());
  return detail::min_norm_distance(wrenches) > 1e-9 * scale;
}

}  // namespace

bool origin_outside_wrench_hull(const std::vector<Contact>& contacts,
                                const WrenchSpaceRequest& request) {
  return outside(contact_wrenches(contacts, request));
}

GraspQuality grasp_quality(const std::vector<Contact>& contacts,
                           const WrenchSpaceRequest& request) {
  const Wrenches wrenches = contact_wrenches(contacts, request);
  const bool skip_outside = request.skip_hull_without_force_closure || !request.compute_volume;
  if (skip_outside && outside(wrenches)) return {};
  if (!request.compute_volume) {
    if (const auto facet = detail::nearest_hull_facet(wrenches)) {
      GraspQuality quality;
      quality.nearest_facet_normal = facet->normal;
      quality.force_closure = facet->offset > request.force_closure_margin;
      quality.epsilon = quality.force_closure ? facet->offset : 0.0;
      return quality;
    }
    GraspQuality quality = wrench_hull_quality(wrenches, request);
    quality.volume = 0.0;  // as documented for this mode, whichever method answered
    return quality;
  }
  return wrench_hull_quality(wrenches, request);
}

}  // namespace primgrasp
