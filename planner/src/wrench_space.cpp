#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/planner/wrench_space.hpp>
#include <sstream>
#include <string>
#include <utility>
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

/// First edge direction of contact i's cone, in the order documented in the header. Every
/// fallback after the contact's own data is a symmetric function of the other contacts, so
/// the choice does not depend on the order of the contacts.
Eigen::Vector3d first_tangent(const std::vector<Contact>& contacts, std::size_t i,
                              const Eigen::Vector3d& n, const WrenchSpaceRequest& request) {
  // A direction counts as parallel to n when its tangential part is below 1e-6 of the
  // object's size (rho); far above roundoff, far below any real lever arm.
  const double min_length = 1e-6 * request.max_radius;
  const Contact& contact = contacts[i];
  Eigen::Vector3d t = tangential_direction(contact.tangent, n, 1e-9);
  if (!t.isZero()) return t;
  t = tangential_direction(contact.position - request.center_of_mass, n, min_length);
  if (!t.isZero()) return t;
  if (contacts.size() > 1) {
    // Offsets d_j = p_j - p_i to the other contacts: their mean; then their mean weighted by
    // |d_j|^2 / rho^2 (differs from the plain mean when the other contacts balance around
    // p_i's normal at different distances); then the mean of the other contacts' normals.
    Eigen::Vector3d mean_offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d weighted_offset = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
    const double others = static_cast<double>(contacts.size() - 1);
    const double rho2 = request.max_radius * request.max_radius;
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (j == i) continue;
      const Eigen::Vector3d offset = contacts[j].position - contact.position;
      mean_offset += offset / others;
      weighted_offset += offset.squaredNorm() / (rho2 * others) * offset;
      mean_normal += contacts[j].normal.normalized() / others;
    }
    t = tangential_direction(mean_offset, n, min_length);
    if (!t.isZero()) return t;
    t = tangential_direction(weighted_offset, n, min_length);
    if (!t.isZero()) return t;
    t = tangential_direction(mean_normal, n, 1e-6);
    if (!t.isZero()) return t;
  }
  // Only a grasp symmetric about this contact's normal (e.g. a regular tetrahedron about the
  // centre of mass) gets here: no direction that moves with it exists.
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
/// epsilon of the order of roundoff anyway. The singular values are those of the 6 x 6
/// triangle of a QR of the centred n x 6 matrix (the same values; an SVD of n x 6 costs more).
bool spans_six_dimensions(const Wrenches& wrenches) {
  if (wrenches.cols() < 6) return false;
  const Wrench mean = wrenches.rowwise().mean();
  const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(
      (wrenches.colwise() - mean).transpose());
  const Eigen::Matrix<double, 6, 6> triangle =
      qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(triangle);
  const auto& singular = svd.singularValues();  // descending
  return singular(0) > 0.0 && singular(5) > 1e-9 * singular(0);
}

/// An upper bound on epsilon for a flat set (one spans_six_dimensions() rejects): the
/// inscribed ball about the origin is no wider than the set along its thinnest direction, so
/// epsilon <= sigma_6 <= 1e-9 sigma_1 <= 1e-9 sqrt(n) 2 max |w|; doubled for roundoff. A
/// larger epsilon proves the set full-dimensional without the decomposition.
double flat_epsilon_bound(const Wrenches& wrenches, double scale) {
  return 4e-9 * std::sqrt(static_cast<double>(wrenches.cols())) * scale;
}

}  // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const std::vector<Contact>& contacts,
                                                          const WrenchSpaceRequest& request) {
  check_request(request);
  for (std::size_t i = 0; i < contacts.size(); ++i) check_contact(contacts[i], i);

  const int edges = request.cone_edges;
  std::vector<double> cosines(edges);
  std::vector<double> sines(edges);
  for (int k = 0; k < edges; ++k) {
    const double angle = 2.0 * M_PI * k / edges;
    cosines[k] = std::cos(angle);
    sines[k] = std::sin(angle);
  }
  Wrenches wrenches(6, static_cast<Eigen::Index>(contacts.size()) * edges);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& contact = contacts[i];
    const Eigen::Vector3d n = contact.normal.normalized();
    const Eigen::Vector3d t1 = first_tangent(contacts, i, n, request);
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d lever = (contact.position - request.center_of_mass) / request.max_radius;
    for (int k = 0; k < edges; ++k) {
      // Unit normal force into the object plus the friction edge (GraspIt!'s cone).
      const Eigen::Vector3d force = -n + contact.mu * (cosines[k] * t1 + sines[k] * t2);
      const Eigen::Index column = static_cast<Eigen::Index>(i) * edges + k;
      wrenches.col(column).head<3>() = force;
      wrenches.col(column).tail<3>() = lever.cross(force);
    }
  }
  return wrenches;
}

namespace {

/// The quality from one qhull run with `options` ("qhull ..."), or empty when qhull reports an
/// error or its hull has no facet (or, with `strict`, no finite positive volume).
std::optional<GraspQuality> run_qhull(const Wrenches& wrenches, const char* options, bool strict,
                                      const WrenchSpaceRequest& request) {
  // qhull reads (and with some options rewrites) the coordinates: give it its own copy.
  std::vector<coordT> points(wrenches.data(), wrenches.data() + wrenches.size());

  // qhull reports to a FILE*; a null one means stderr. An in-memory stream per call swallows
  // its messages without a shared file or lock. Messages beyond the buffer are dropped.
  char messages[1024];
  const std::unique_ptr<std::FILE, FileCloser> sink(fmemopen(messages, sizeof messages, "w"));
  if (!sink) return std::nullopt;

  // One qhull instance per call (reentrant libqhull_r): no global state, no lock.
  const auto qh_storage = std::make_unique<qhT>();
  qhT* qh = qh_storage.get();
  QHULL_LIB_CHECK
  qh_zero(qh, sink.get());
  std::string command = options;  // qh_new_qhull wants a mutable string
  const int exit_code = qh_new_qhull(qh, 6, static_cast<int>(wrenches.cols()), points.data(), False,
                                     command.data(), nullptr, sink.get());
  std::optional<GraspQuality> result;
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
    const double volume = qh->hasAreaVolume ? qh->totvol : 0.0;
    const bool sane = std::isfinite(largest_offset) && std::isfinite(volume) && volume > 0.0;
    if (nearest_normal != nullptr && (sane || !strict)) {
      GraspQuality quality;
      quality.nearest_facet_normal = Eigen::Map<const Wrench>(nearest_normal);
      quality.volume = volume;
      quality.force_closure = largest_offset < -request.force_closure_margin;
      quality.epsilon = quality.force_closure ? -largest_offset : 0.0;
      result = quality;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_blocks = 0;
  int long_bytes = 0;
  qh_memfreeshort(qh, &long_blocks, &long_bytes);
  return result;
}

double largest_norm(const Wrenches& wrenches) {
  return std::sqrt(wrenches.colwise().squaredNorm().maxCoeff());
}

/// Wolfe's distance puts the origin outside (above 1e-9 of the largest wrench).
bool far_from_hull(const Wrenches& wrenches) {
  return detail::min_norm_distance_above(wrenches, 1e-9 * largest_norm(wrenches));
}

/// The last resort when both qhull runs fail on a full-dimensional set (qhull's 6-D topology
/// errors, e.g. QH6271 on some planar 6-contact grasps): force closure, epsilon and the
/// nearest facet from the min-norm point and the expanding polytope, which do not need the
/// whole hull; the volume from qhull's hull of the joggled input ('QJ': every coordinate moved
/// at random by about 1e-11 of the largest, qhull's fixed default seed, so deterministic), the
/// hull then simplicial and the volume exact up to that joggle (about 1e-11 relative). When
/// the polytope breaks down too, the joggled hull's own epsilon (as approximate).
GraspQuality joggled_quality(const Wrenches& wrenches, const WrenchSpaceRequest& request) {
  const std::optional<GraspQuality> joggled = run_qhull(wrenches, "qhull FA QJ", true, request);
  GraspQuality quality = joggled.value_or(GraspQuality{});
  quality.volume_joggled = joggled.has_value();
  if (far_from_hull(wrenches)) {  // certainly no force closure: the joggle cannot change that
    quality.force_closure = false;
    quality.epsilon = 0.0;
  } else if (const auto facet = detail::nearest_hull_facet(wrenches)) {
    quality.nearest_facet_normal = facet->normal;
    quality.force_closure = facet->offset > request.force_closure_margin;
    quality.epsilon = quality.force_closure ? facet->offset : 0.0;
  }
  return quality;
}

}  // namespace

GraspQuality wrench_hull_quality(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches,
                                 const WrenchSpaceRequest& request) {
  if (wrenches.cols() < 7 || !wrenches.allFinite() || !spans_six_dimensions(wrenches)) return {};
  // The polytope's whole hull; qhull only when it breaks down (or on request).
  if (request.volume_method == HullVolumeMethod::polytope) {
    if (const auto hull = detail::whole_hull(wrenches)) {
      GraspQuality quality;
      quality.nearest_facet_normal = hull->nearest.normal;
      quality.volume = hull->volume;
      quality.force_closure = hull->nearest.offset > request.force_closure_margin;
      quality.epsilon = quality.force_closure ? hull->nearest.offset : 0.0;
      return quality;
    }
  }
  // "FA": compute area and volume (qh->totvol). First without merging ('Q0') and with
  // triangulated output ('Qt'): 2-4x faster, and when qhull finds no precision error its
  // hull is the same (volume and epsilon within 1e-9 relative, see the tests). On an error
  // (near-degenerate input: coplanar facets) the 6-D defaults, 'Qx' exact merges and 'C-0'
  // roundoff merging, exact up to the merges. When those fail too (a topology error such as
  // QH6271 on some planar 6-contact grasps, about 1 in 300 of them): joggled_quality(), so a
  // force-closure grasp keeps its force closure and epsilon.
  if (request.fast_qhull) {
    if (const auto quality = run_qhull(wrenches, "qhull FA Qt Q0", true, request)) return *quality;
  }
  if (const auto quality = run_qhull(wrenches, "qhull FA", false, request)) return *quality;
  return joggled_quality(wrenches, request);
}

double wrench_hull_distance(const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches) {
  return detail::min_norm_distance(wrenches);
}

namespace {

bool outside(const Wrenches& wrenches) {
  if (wrenches.cols() < 7 || !wrenches.allFinite() || !spans_six_dimensions(wrenches)) {
    return true;
  }
  return far_from_hull(wrenches);
}

/// grasp_quality() without the volume: outside() first (as documented), then the expanding
/// polytope; qhull only when the expansion breaks down. The flatness test of outside() runs
/// only when epsilon is small enough for a flat set (flat_epsilon_bound()): the answer is
/// the same, the decomposition is skipped for every clear force closure.
///
/// With `force_closure_only` the polytope stops once its nearest facet is farther than both
/// the margin and the flatness bound: beyond the bound the flatness test would pass and
/// beyond the margin force closure holds, so the decision is the one the full search makes
/// (the polytope only grows, its nearest facet only recedes); the caller discards epsilon.
/// request.force_closure_known skips the min-norm test (a force closure implies its answer).
GraspQuality epsilon_without_volume(const Wrenches& wrenches, const WrenchSpaceRequest& request,
                                    bool force_closure_only = false) {
  const bool near_known = request.force_closure_known && !force_closure_only;
  if (wrenches.cols() < 7 || !wrenches.allFinite() || (!near_known && far_from_hull(wrenches)))
    return {};
  const double flat_bound = flat_epsilon_bound(wrenches, largest_norm(wrenches));
  const double stop_above = force_closure_only ? std::max(request.force_closure_margin, flat_bound)
                                               : std::numeric_limits<double>::infinity();
  if (const auto facet = detail::nearest_hull_facet(wrenches, stop_above)) {
    if (facet->offset <= flat_bound && !spans_six_dimensions(wrenches)) return {};
    GraspQuality quality;
    quality.nearest_facet_normal = facet->normal;
    quality.force_closure = facet->offset > request.force_closure_margin;
    quality.epsilon = quality.force_closure ? facet->offset : 0.0;
    return quality;
  }
  if (!spans_six_dimensions(wrenches)) return {};
  GraspQuality quality = wrench_hull_quality(wrenches, request);
  quality.volume = 0.0;  // as documented for this mode, whichever method answered
  quality.volume_joggled = false;
  return quality;
}

}  // namespace

bool origin_outside_wrench_hull(const std::vector<Contact>& contacts,
                                const WrenchSpaceRequest& request) {
  return outside(contact_wrenches(contacts, request));
}

GraspQuality grasp_quality(const std::vector<Contact>& contacts,
                           const WrenchSpaceRequest& request) {
  const Wrenches wrenches = contact_wrenches(contacts, request);
  if (!request.compute_epsilon) {
    GraspQuality quality;  // epsilon, volume and the facet zero, as documented
    quality.force_closure = epsilon_without_volume(wrenches, request, true).force_closure;
    return quality;
  }
  if (!request.compute_volume) return epsilon_without_volume(wrenches, request);
  if (request.skip_hull_without_force_closure && outside(wrenches)) return {};
  return wrench_hull_quality(wrenches, request);
}

WrenchCongruenceKey wrench_congruence_key(const std::vector<Contact>& contacts,
                                          const WrenchSpaceRequest& request) {
  check_request(request);
  for (std::size_t i = 0; i < contacts.size(); ++i) check_contact(contacts[i], i);
  const Eigen::Index n = static_cast<Eigen::Index>(contacts.size());
  Eigen::Matrix3Xd vectors(3, 3 * n);
  WrenchCongruenceKey key;
  key.mu.reserve(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d normal = contacts[i].normal.normalized();
    const Eigen::Index column = 3 * static_cast<Eigen::Index>(i);
    vectors.col(column) = (contacts[i].position - request.center_of_mass) / request.max_radius;
    vectors.col(column + 1) = normal;
    vectors.col(column + 2) = first_tangent(contacts, i, normal, request);
    key.mu.push_back(contacts[i].mu);
  }
  key.gram = vectors.transpose() * vectors;
  key.vectors = std::move(vectors);
  return key;
}

bool congruent(const WrenchCongruenceKey& a, const WrenchCongruenceKey& b, double tolerance) {
  if (a.mu.size() != b.mu.size() || a.gram.rows() != b.gram.rows()) return false;
  for (std::size_t i = 0; i < a.mu.size(); ++i)
    if (std::abs(a.mu[i] - b.mu[i]) > 1e-12 * std::max(a.mu[i], b.mu[i])) return false;
  return ((a.gram - b.gram).cwiseAbs().array() <= tolerance).all();
}

Eigen::Matrix<double, 6, 6> congruence_map(const WrenchCongruenceKey& from,
                                           const WrenchCongruenceKey& to) {
  if (from.vectors.cols() != to.vectors.cols()) {
    throw InputError("congruence_map: the keys have " + std::to_string(from.vectors.cols() / 3) +
                     " and " + std::to_string(to.vectors.cols() / 3) + " contacts: must be equal");
  }
  // Q = U V^T from the SVD of to.vectors from.vectors^T minimises |Q from - to| over the
  // orthogonal maps; for congruent keys it takes the one set onto the other.
  const Eigen::Matrix3d cross = to.vectors * from.vectors.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d q = svd.matrixU() * svd.matrixV().transpose();
  Eigen::Matrix<double, 6, 6> map = Eigen::Matrix<double, 6, 6>::Zero();
  map.topLeftCorner<3, 3>() = q;
  map.bottomRightCorner<3, 3>() = (q.determinant() < 0.0 ? -1.0 : 1.0) * q;
  return map;
}

}  // namespace primgrasp
