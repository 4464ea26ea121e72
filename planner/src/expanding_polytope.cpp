#include "expanding_polytope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace primgrasp::detail {
namespace {

using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Point = Eigen::Matrix<double, 6, 1>;

/// A simplicial facet of the growing polytope with its six neighbours: neighbours[k] is the
/// facet across the ridge that omits vertices[k] (quickhull's adjacency), so the horizon of a
/// new point is found by walking from the facet it sees, not by matching all ridges.
///
/// Two cache lines: the plane and the neighbours (what the walks read) first.
struct alignas(64) Facet {
  /// User-provided, so that facets_.emplace_back() runs the initialisers below alone: the
  /// value-initialisation of an implicit constructor zeroes all 128 bytes first (a rep stos
  /// per new facet, a tenth of the time of add()).
  Facet() {}
  Point normal;         // unit, pointing away from the interior point
  double offset = 0.0;  // normal . x = offset on the facet
  std::array<int, 6> neighbours{};
  std::array<int, 6> vertices{};
  /// With volume tracking: det(vertices - interior) times orientation, over the interior's
  /// depth beneath the plane (offset - normal . interior), i.e. +-5! times the facet's 5-D
  /// content; the cone from the interior is content * depth / 6!.
  double content = 0.0;
  /// A bound on how far roundoff leaves the facet's own vertices off its plane.
  float spread = 0.0f;
  /// A bound on the relative error of content carried from the facets it replaced (0 for a
  /// determinant).
  float drift = 0.0f;
  bool alive = true;
  bool exact = true;  // plane from the QR of its edges, not from its neighbours' planes
  /// +1 or -1: the orientation of the vertex order in the surface's coherent orientation
  /// (a new facet inherits the one of the facet it replaces on the horizon ridge, in whose
  /// slots it puts the apex).
  std::int8_t orientation = 1;
};
static_assert(sizeof(Facet) == 128, "a facet fills two cache lines");

/// The first of a facet's six neighbour slots that names facet `f` (-1: none), and how many do
/// (one on a sound surface). By selects: the slot is anywhere, so a branch on each mispredicts.
struct SlotNaming {
  int first = -1;
  int count = 0;
};
SlotNaming slot_naming(const std::array<int, 6>& neighbours, int f) {
  SlotNaming slot;
  for (int j = 5; j >= 0; --j) {
    const bool match = neighbours[j] == f;
    slot.first = match ? j : slot.first;
    slot.count += match;
  }
  return slot;
}

/// det of the six rows by Gaussian elimination with partial pivoting on a plain array, rows
/// swapped by pointer (Eigen's LU of a 6 x 6 costs several times more through its general
/// blocked code).
double determinant(std::array<std::array<double, 6>, 6>& rows) {
  std::array<double*, 6> row{};
  for (int i = 0; i < 6; ++i) row[i] = rows[i].data();
  double product = 1.0;
  for (int k = 0; k < 6; ++k) {
    int pivot = k;
    for (int i = k + 1; i < 6; ++i) {
      if (std::abs(row[i][k]) > std::abs(row[pivot][k])) pivot = i;
    }
    if (pivot != k) {
      std::swap(row[k], row[pivot]);
      product = -product;
    }
    const double diagonal = row[k][k];
    if (diagonal == 0.0) return 0.0;
    product *= diagonal;
    const double inverse = 1.0 / diagonal;
    for (int i = k + 1; i < 6; ++i) {
      const double factor = row[i][k] * inverse;
      for (int j = k + 1; j < 6; ++j) row[i][j] -= factor * row[k][j];
    }
  }
  return product;
}

/// Gives `facet` the vertices and the plane normal . x = offset, flipped if need be so that
/// `interior` lies beneath it.
void set_plane(Facet& facet, const std::array<int, 6>& vertices, const Point& normal, double offset,
               const Point& interior) {
  // By a factor +-1 (exact: the same bits as negating), not a branch: which way a new
  // plane comes out is as good as random.
  const double sign = normal.dot(interior) > offset ? -1.0 : 1.0;
  facet.vertices = vertices;
  facet.normal = sign * normal;
  facet.offset = sign * offset;
}

/// The hyperplane through `vertices`, oriented away from `interior`. False when the six
/// points are (numerically) flat: the smallest diagonal of the QR of the edges below 1e-13 of
/// the point scale.
bool facet_plane(const Points& points, const std::array<int, 6>& vertices, const Point& interior,
                 double scale, Facet& facet) {
  Eigen::Matrix<double, 6, 5> edges;
  const Point origin = points.col(vertices[0]);
  for (int k = 0; k < 5; ++k) edges.col(k) = points.col(vertices[k + 1]) - origin;
  // Householder reflections by hand: the normal is the last column of Q, i.e. the unit
  // vector e_6 reflected back through the five reflections; no Q matrix is formed.
  std::array<Point, 5> reflectors;
  std::array<double, 5> betas{};
  for (int k = 0; k < 5; ++k) {
    const auto x = edges.col(k).tail(6 - k);
    const double norm = x.norm();
    if (norm < 1e-13 * scale) return false;  // |R_kk| = norm: flat
    Point v = Point::Zero();
    v.tail(6 - k) = x;
    v(k) += x(0) >= 0.0 ? norm : -norm;
    const double beta = 2.0 / v.tail(6 - k).squaredNorm();
    reflectors[k] = v;
    betas[k] = beta;
    for (int j = k + 1; j < 5; ++j) {
      const double dot = v.tail(6 - k).dot(edges.col(j).tail(6 - k));
      edges.col(j).tail(6 - k) -= beta * dot * v.tail(6 - k);
    }
  }
  Point normal = Point::Unit(5);
  for (int k = 4; k >= 0; --k) {
    const double dot = reflectors[k].tail(6 - k).dot(normal.tail(6 - k));
    normal.tail(6 - k) -= betas[k] * dot * reflectors[k].tail(6 - k);
  }
  set_plane(facet, vertices, normal, normal.dot(origin), interior);
  facet.spread = 0.0f;  // roundoff of the QR only
  return true;
}

/// The plane through the horizon ridge between the visible facet `seen` and the hidden
/// facet `hidden`, and the point p (h_seen, h_hidden: its heights above the two planes):
/// every hyperplane through that ridge has its normal in the span of the two facets'
/// normals, and a h_seen + b h_hidden = 0 puts p on it. Twenty flops instead of a QR; false when
/// roundoff leaves one of the six vertices farther than 1e-13 of the scale from the plane (nearly
/// coplanar neighbours), and the caller falls back to facet_plane().
bool pencil_plane(const Points& points, const Facet& seen, double h_seen, const Facet& hidden,
                  double h_hidden, const std::array<int, 6>& vertices, const Point& interior,
                  double scale, Facet& facet) {
  Point normal = h_seen * hidden.normal - h_hidden * seen.normal;
  const double length = normal.norm();
  if (!(length > 0.0)) return false;
  normal /= length;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (int v : vertices) {
    const double height = normal.dot(points.col(v));
    low = std::min(low, height);
    high = std::max(high, height);
  }
  if (high - low > 1e-13 * scale) return false;
  set_plane(facet, vertices, normal, 0.5 * (low + high), interior);
  facet.spread = static_cast<float>(0.5 * (high - low));
  facet.exact = false;
  return true;
}

/// Seven affinely independent points spanning a large simplex (greedy: each next point is
/// the farthest from the affine hull of those chosen), or empty.
std::optional<std::array<int, 7>> initial_simplex(const Points& points, double scale) {
  std::array<int, 7> chosen{};
  Eigen::Index first = 0;
  points.row(0).maxCoeff(&first);
  chosen[0] = static_cast<int>(first);
  // Residuals of all points against the affine hull of those chosen, updated in place by
  // one orthonormal direction per step (modified Gram-Schmidt).
  Points residuals = points.colwise() - points.col(first);
  for (int k = 1; k < 7; ++k) {
    Eigen::Index best = 0;
    const double best_squared = residuals.colwise().squaredNorm().maxCoeff(&best);
    if (std::sqrt(best_squared) < 1e-9 * scale) return std::nullopt;
    chosen[k] = static_cast<int>(best);
    const Point direction = residuals.col(best) / std::sqrt(best_squared);
    residuals -= direction * (direction.transpose() * residuals);
  }
  return chosen;
}

/// The ridges of the new facets that contain the apex, each shared by exactly two new facets:
/// a small open-addressing table keyed by the ridge's vertex set (a bit mask) pairs them.
class ApexRidgeTable {
 public:
  /// Starts a round; `entries` bounds the insertions of the round. Entries of earlier rounds
  /// count as empty (no clearing).
  void clear(std::size_t entries) {
    // At most one key per two insertions, and a table four times the insertions: a load of
    // 1/8 to 1/4, so that a probe seldom runs on (each run-on a misprediction; twice the
    // insertions measured ~3% slower on real grasps).
    std::size_t size = 64;
    shift_ = 58;
    while (size < 4 * entries) {
      size *= 2;
      --shift_;
    }
    if (size > entries_.size() || round_ == std::numeric_limits<int>::max()) {
      entries_.assign(std::max(size, entries_.size()), Entry{});
      round_ = 0;
    }
    ++round_;
    unpaired_ = 0;
    mask_ = size - 1;  // this round's part of the table only: fewer cache lines
  }
  /// Records that slot `owner & 7` of facet `owner >> 3` is the ridge named by `key`; returns
  /// the owner recorded earlier under the same key, or -1 for the first. A third facet on one
  /// ridge (roundoff broke the surface) gives -2. (Branches, not selects, for first and second
  /// claims: selects measured slower here, a longer chain per claim.)
  int pair(std::uint64_t key, int owner) {
    // Fibonacci hashing: the top bits of the product depend on all the bits of the mask.
    for (std::size_t i = (key * 0x9E3779B97F4A7C15ull) >> shift_;; i = (i + 1) & mask_) {
      Entry& entry = entries_[i];
      if (entry.round != round_) {
        entry = Entry{key, owner, round_};
        ++unpaired_;
        return -1;
      }
      if (entry.key == key) {
        if (entry.owner < 0) return -2;
        const int first = entry.owner;
        entry.owner = -1;  // paired: a third claim is an error
        --unpaired_;
        return first;
      }
    }
  }
  /// Whether every ridge recorded this round was paired.
  bool all_paired() const { return unpaired_ == 0; }

 private:
  /// A ridge's name, the first facet that named it (facet << 3 | slot; -1 once paired) and
  /// the round that wrote the entry: 16 bytes.
  struct Entry {
    std::uint64_t key = 0;
    int owner = -1;
    int round = 0;
  };
  std::vector<Entry> entries_;
  std::size_t mask_ = 0;
  int shift_ = 58;  // 64 - log2 of this round's size
  int round_ = 0;
  int unpaired_ = 0;
};

/// The growing polytope: a closed simplicial surface around an interior point, grown by
/// beneath-beyond steps. nearest_hull_facet() grows it towards the origin's nearest boundary
/// only; whole_hull() until no point lies beyond any facet.
class Polytope {
 public:
  /// The initial simplex of `points` (kept by reference until the next start()); false when
  /// they are flat, fewer than 7 or more than 65535. Forgets the previous polytope but keeps its
  /// memory.
  bool start(const Points& points, bool track_volume) {
    points_ = &points;
    track_volume_ = track_volume;
    use_masks_ = points.cols() <= 64;
    // Dead facets' slots are reused only where no index outlives its facet: not in
    // nearest_hull_facet()'s queue, not for link_apex_ridges() (new facets come last there).
    recycle_ = track_volume && use_masks_;
    if (points.cols() < 7 || points.cols() > 65535) return false;
    scale_ = std::sqrt(points.colwise().squaredNorm().maxCoeff());
    round_ = -1;
    marks_.clear();  // the rounds start again: forget the old stamps
    const auto simplex = initial_simplex(*points_, scale_);
    if (!simplex) return false;
    interior_ = Point::Zero();
    for (int v : *simplex) interior_ += points_->col(v) / 7.0;
    facets_.clear();
    facets_.reserve(512);
    free_.clear();
    made_ = 7;
    // Facet k omits simplex vertex k; its neighbour across vertex j (j != k) omits j too.
    for (int skip = 0; skip < 7; ++skip) {
      std::array<int, 6> vertices{};
      std::array<int, 6> neighbours{};
      for (int k = 0, m = 0; k < 7; ++k) {
        if (k == skip) continue;
        vertices[m] = (*simplex)[k];
        neighbours[m] = k;
        ++m;
      }
      Facet facet;
      if (!facet_plane(*points_, vertices, interior_, scale_, facet)) return false;
      facet.neighbours = neighbours;
      facet.orientation = skip % 2 == 0 ? 1 : -1;  // the boundary of the simplex
      if (track_volume_) facet.content = exact_content(facet);
      facets_.push_back(facet);
    }
    return true;
  }

  /// The beneath-beyond step for the point `apex`, beyond the live facet `seen`: removes the
  /// facets it sees (a connected set containing `seen`), cones it to their horizon; the new
  /// facets are created(). False when roundoff broke the surface (the caller gives up).
  ///
  /// Facets the point lies on (within tolerance(): coplanar, as where it shares the 2-flat of
  /// a contact's cone edges) stay, and the new facets on their ridges lie in their planes.
  /// But the facets beyond by more than the tolerance may touch only through coplanar ones:
  /// left alone, the walk would miss the rest of them and the surface fold (volume 0.3% off
  /// on a real grasp). So when the walk met a coplanar facet and more facets beyond lie
  /// behind coplanar ones, the step walks again taking the coplanar facets it reaches as
  /// visible too: the cone from a point on a facet's plane over that facet's outer ridges
  /// covers it, so the surface stays convex.
  bool add(int apex, int seen) {
    const Point p = points_->col(apex);
    marks_.resize(facets_.size());
    created_.clear();
    parents_.clear();
    parent_slots_.clear();
    walk(p, seen, false);
    if (coplanars_ > 0 && beyond_coplanar(p)) walk(p, seen, true);
    // At most six new facets per visible one: room for all, so that references into facets_
    // stay valid while they are made.
    const std::size_t first_new = facets_.size();
    if (facets_.capacity() < first_new + 6 * visible_.size()) {
      facets_.reserve(std::max(2 * facets_.capacity(), first_new + 6 * visible_.size()));
    }
    if (use_masks_) apex_ridges_.clear(5 * horizon_ridges_);
    for (std::size_t ridge = 0; ridge < horizon_ridges_; ++ridge) {
      const auto [f, k] = horizon_[ridge];
      const int g = facets_[f].neighbours[k];
      // Horizon ridge: f's vertices without vertices[k]; the new facet puts the apex there.
      int created = static_cast<int>(facets_.size());
      if (recycle_ && !free_.empty()) {
        created = free_.back();
        free_.pop_back();
        facets_[created].alive = true;  // every other field is set below
        facets_[created].exact = true;
      } else {
        facets_.emplace_back();
      }
      Facet& facet = facets_[created];
      ++made_;
      const Facet& parent = facets_[f];
      std::array<int, 6> vertices = parent.vertices;
      vertices[k] = apex;
      if (!pencil_plane(*points_, parent, marks_[f].height, facets_[g], marks_[g].height, vertices,
                        interior_, scale_, facet) &&
          !facet_plane(*points_, vertices, interior_, scale_, facet)) {
        return false;
      }
      facet.orientation = parent.orientation;
      if (track_volume_) {
        // The new facet shares the ridge without vertices[k] with f: their contents are
        // as the heights of each one's own vertex off the ridge above the other's plane
        // (p above f's, vertices[k] beneath the new one's), sign included (a fold flips
        // it). From roundoff-sized heights the ratio means nothing, and each ratio adds
        // the planes' errors over the heights to the error carried: the determinant when
        // a height is small or the error bound would pass kMaxDrift.
        const double above = marks_[f].height;
        const double beneath = facet.offset - facet.normal.dot(points_->col(parent.vertices[k]));
        const double roundoff = 8.0 * std::numeric_limits<double>::epsilon() * scale_;
        const double drift =
            parent.drift + (parent.spread + roundoff) / above + (facet.spread + roundoff) / beneath;
        if (above > kContentTrust * scale_ && beneath > kContentTrust * scale_ &&
            drift <= kMaxDrift) {
          facet.content = parent.content * (above / beneath);
          facet.drift = static_cast<float>(drift);
        } else {
          facet.content = exact_content(facet);
          facet.drift = 0.0f;
        }
      }
      facet.neighbours.fill(-1);
      facet.neighbours[k] = g;
      // g's slot that names f (the first, as std::find).
      std::array<int, 6>& back = facets_[g].neighbours;
      const int link = slot_naming(back, f).first;
      if (link < 0) return false;  // broken adjacency
      back[link] = created;
      created_.push_back(created);

      if (use_masks_) {
        // Each apex ridge by its vertex set: the twin is the other new facet holding it.
        std::uint64_t mask = 0;
        for (int v : vertices) mask |= std::uint64_t{1} << v;
        // The five slots other than k, from k + 1 on: no branch on m == k, which is
        // anywhere (the order of the claims changes no link, nor whether all pair).
        for (int step = 1; step < 6; ++step) {
          const int m = k + step < 6 ? k + step : k + step - 6;
          const std::uint64_t ridge = mask & ~(std::uint64_t{1} << vertices[m]);
          const int twin = apex_ridges_.pair(ridge, created << 3 | m);
          if (twin == -2) return false;  // not a closed simplicial surface
          // The twin's slot names this facet; on a first claim a scratch slot does (no
          // branch), and facet.neighbours[m] stays -1 (twin >> 3).
          facet.neighbours[m] = twin >> 3;
          int* const back_link = twin >= 0 ? &facets_[twin >> 3].neighbours[twin & 7] : &scratch_;
          *back_link = created;
        }
      } else {
        // f dies: its slot k now names the new facet on that ridge, for link_apex_ridges().
        facets_[f].neighbours[k] = created;
        parents_.push_back(f);
        parent_slots_.push_back(k);
      }
    }
    if (use_masks_) {
      if (!apex_ridges_.all_paired()) return false;  // roundoff broke the surface
    } else {
      for (std::size_t i = 0; i < created_.size(); ++i) {
        if (!link_apex_ridges(created_[i], parents_[i], parent_slots_[i], first_new)) return false;
      }
    }
    for (int f : visible_) facets_[f].alive = false;
    // Their slots take the next step's new facets: fewer cache lines (the caller has read
    // alive before that).
    if (recycle_) free_.insert(free_.end(), visible_.begin(), visible_.end());
    return true;
  }

  /// Finds the neighbours of the new facet `created` (made on slot k of the visible facet f)
  /// across its ridges through the apex. The ridge without vertices[m] holds the 4-face Q of
  /// f's vertices less vertices[k] and vertices[m], and the apex; its other facet is the new
  /// one on the next horizon ridge around Q. So rotate about Q through the visible facets:
  /// leave f across its ridge without vertices[m] (Q and b = vertices[k]); a visible facet
  /// entered across Q + {b} holds one more vertex c and is left across Q + {c}, until the
  /// facet across is a new one, made on that ridge: the twin. No hash of vertex sets; false
  /// when the surface is broken (no twin within the visible facets, a ridge claimed twice).
  bool link_apex_ridges(int created, int f, int k, std::size_t first_new) {
    for (int m = 0; m < 6; ++m) {
      if (m == k || facets_[created].neighbours[m] >= 0) continue;
      int facet = f;
      int cross = m;  // slot of the vertex whose opposite ridge is crossed next
      int kept = k;   // slot of the vertex off Q on that ridge (b)
      for (std::size_t steps = 0;; ++steps) {
        if (steps > visible_.size()) return false;
        const int across = facets_[facet].neighbours[cross];
        if (across >= static_cast<int>(first_new)) {
          // The new facet on that ridge: it put the apex in slot `cross`, and its ridge
          // through the apex and Q omits b, in slot `kept`.
          Facet& twin = facets_[across];
          if (across == created ||
              (twin.neighbours[kept] >= 0 && twin.neighbours[kept] != created)) {
            return false;
          }
          twin.neighbours[kept] = created;
          facets_[created].neighbours[m] = across;
          break;
        }
        const Facet& next = facets_[across];
        const int b = facets_[facet].vertices[kept];
        int b_slot = -1;
        int c_slot = -1;  // opposite the ridge shared with `facet`
        for (int j = 0; j < 6; ++j) {
          if (next.vertices[j] == b) b_slot = j;
          if (next.neighbours[j] == facet) c_slot = j;
        }
        if (b_slot < 0 || c_slot < 0) return false;
        facet = across;
        cross = b_slot;
        kept = c_slot;
      }
    }
    return true;
  }

  /// The facets `p` sees, from `seen` on through their neighbours, into visible_ (and
  /// marks_ for this round: heights of all classified, whether beyond); coplanar ones count as
  /// seen with `take_coplanar`, else go to coplanar_. The horizon ridges (visible facet, slot
  /// of the hidden neighbour) into horizon_, in the order of visible_ and of the slots.
  ///
  /// Whether a neighbour is new this round, beyond, coplanar or hidden is as good as random:
  /// branches on those mispredict often, so the lists grow by selects (each entry written,
  /// kept by advancing the count) and every neighbour's height is computed (the same bits
  /// for one classified already, whose mark stays).
  void walk(const Point& p, int seen, bool take_coplanar) {
    ++round_;
    visible_.clear();
    // Each facet enters the stack and coplanar_ once a round at most; six horizon ridges
    // per visible facet at most.
    const std::size_t room = facets_.size() + 1;
    if (stack_.size() < room) stack_.resize(room);
    if (coplanar_.size() < room) coplanar_.resize(room);
    if (horizon_.size() < 6 * room) horizon_.resize(6 * room);
    int* const stack = stack_.data();
    int* const coplanar = coplanar_.data();
    std::pair<int, int>* const horizon = horizon_.data();
    std::size_t top = 0;
    std::size_t coplanars = 0;
    std::size_t ridges = 0;
    stack[top++] = seen;
    marks_[seen].height = height(seen, p);
    marks_[seen].stamp = 2 * round_ + 1;
    const double threshold = take_coplanar ? -tolerance() : tolerance();
    while (top > 0) {
      const int f = stack[--top];
      visible_.push_back(f);
      const std::array<int, 6>& neighbours = facets_[f].neighbours;
      for (int k = 0; k < 6; ++k) {
        const int g = neighbours[k];
        Mark& mark = marks_[g];
        const bool fresh = mark.stamp >> 1 != round_;
        const double h = height(g, p);
        const bool beyond = fresh ? h > threshold : (mark.stamp & 1) != 0;
        mark.height = h;
        mark.stamp = 2 * round_ + beyond;
        stack[top] = g;
        top += fresh & beyond;
        coplanar[coplanars] = g;
        coplanars += fresh & !beyond & (h >= -tolerance());
        horizon[ridges] = {f, k};
        ridges += !beyond;
      }
    }
    coplanars_ = coplanars;
    horizon_ridges_ = ridges;
  }

  /// Whether a facet beyond `p` by more than the tolerance, not yet visible, lies behind the
  /// coplanar facets the last walk met (through coplanar facets only). By selects, as walk().
  bool beyond_coplanar(const Point& p) {
    int* const stack = stack_.data();  // room for each facet once, as in walk()
    std::size_t top = 0;
    for (std::size_t i = 0; i < coplanars_; ++i) {
      stack[top++] = coplanar_[i];
      marks_[coplanar_[i]].stamp2 = round_;
    }
    while (top > 0) {
      const int f = stack[--top];
      bool found = false;
      for (int g : facets_[f].neighbours) {
        Mark& mark = marks_[g];
        // Not looked at yet, nor classified by the walk (visible or beneath).
        const bool open = (mark.stamp2 != round_) & (mark.stamp >> 1 != round_);
        mark.stamp2 = round_;
        // A branch on open, though: about a quarter are, and the heights of the others
        // would be most of the work on some grasps (three contacts: 4x the heights).
        if (!open) continue;
        const double h = height(g, p);
        found |= h > tolerance();
        stack[top] = g;
        top += h >= -tolerance();
      }
      if (found) return true;
    }
    return false;
  }

  /// Replaces facet f's plane by the one from its own vertices (as qhull computes it), keeping
  /// its neighbours; false when they are flat.
  bool make_exact(int f) {
    Facet& facet = facets_[f];
    if (facet.exact) return true;
    const auto neighbours = facet.neighbours;
    if (!facet_plane(*points_, facet.vertices, interior_, scale_, facet)) return false;
    facet.neighbours = neighbours;
    facet.exact = true;
    return true;
  }

  /// Facet::content from the determinant of the facet's vertices less the interior point.
  double exact_content(const Facet& facet) const {
    std::array<std::array<double, 6>, 6> edges{};
    for (int k = 0; k < 6; ++k) {
      for (int d = 0; d < 6; ++d) edges[k][d] = (*points_)(d, facet.vertices[k]) - interior_(d);
    }
    return facet.orientation * determinant(edges) / depth(facet);
  }
  /// How far the interior point lies beneath the facet's plane (> 0).
  double depth(const Facet& facet) const { return facet.offset - facet.normal.dot(interior_); }

  /// Signed height of p above facet f's plane.
  double height(int f, const Point& p) const {
    return facets_[f].normal.dot(p) - facets_[f].offset;
  }
  /// A point counts as beyond a facet when farther than this: roundoff of the plane offsets.
  double tolerance() const { return 1e-12 * scale_; }
  const Points& points() const { return *points_; }
  const Point& interior() const { return interior_; }
  std::vector<Facet>& facets() { return facets_; }
  /// Facets made since start(), the simplex's included.
  int made() const { return made_; }
  const std::vector<int>& visible() const { return visible_; }
  const std::vector<int>& created() const { return created_; }

 private:
  /// Facet::content propagates from a facet to its successor on a horizon ridge when both
  /// heights of the ratio exceed this (relative to the point scale); else the determinant.
  static constexpr double kContentTrust = 1e-4;
  /// And when the bound on its relative error (Facet::drift) stays below this: a tenth of the
  /// 1e-9 to which the tests hold the volume (1e-11 cost a quarter more time on real grasps).
  static constexpr double kMaxDrift = 1e-10;
  const Points* points_ = nullptr;
  bool track_volume_ = false;
  double scale_ = 0.0;
  Point interior_ = Point::Zero();
  std::vector<Facet> facets_;
  // Per-step state, reused: the visible facets, the new ones, and the facets classified in
  // this step.
  int round_ = -1;
  std::vector<int> visible_;
  std::vector<int> created_;
  std::vector<int> stack_;
  /// Per facet, what the walks of a step found: one array, so that a facet's marks share a
  /// cache line.
  struct Mark {
    double height = 0.0;  // of this step's point above the facet, once classified
    int stamp = -2;       // 2 * the walk's round that classified it, + 1 when beyond
    int stamp2 = -1;      // round in which beyond_coplanar() looked at it
  };
  std::vector<Mark> marks_;
  /// (visible facet, slot of the hidden neighbour): the first horizon_ridges_ entries.
  std::vector<std::pair<int, int>> horizon_;
  std::size_t horizon_ridges_ = 0;
  std::size_t coplanars_ = 0;      // entries of coplanar_ this step
  std::vector<int> coplanar_;      // facets the walk found the point on (not taken)
  bool use_masks_ = false;         // apex ridges named by vertex masks (<= 64 points)
  bool recycle_ = false;           // new facets take the slots of those dead in earlier steps
  std::vector<int> free_;          // those slots
  int made_ = 0;                   // facets made since start()
  ApexRidgeTable apex_ridges_;     // pairs them then
  int scratch_ = 0;                // written instead of a twin's link on a first claim
  std::vector<int> parents_;       // else: the visible facet each created one replaces
  std::vector<int> parent_slots_;  // and the slot of its ridge that it holds
};

}  // namespace

std::optional<NearestFacet> nearest_hull_facet(const Points& points, double stop_above) {
  // One polytope per thread, reused: its facets and tables keep their memory between calls
  // (fresh megabytes per hull cost more in page faults than the hull itself).
  thread_local Polytope polytope;
  if (!polytope.start(points, false)) return std::nullopt;
  std::vector<Facet>& facets = polytope.facets();

  // A min-heap of (offset, facet index), as std::priority_queue keeps it (the same order,
  // ties to the lower index) but on a vector kept per thread: no allocation per call. Dead
  // facets are skipped.
  using Entry = std::pair<double, int>;
  thread_local std::vector<Entry> nearest_first;
  nearest_first.clear();
  const auto push = [](double offset, int f) {
    nearest_first.emplace_back(offset, f);
    std::push_heap(nearest_first.begin(), nearest_first.end(), std::greater<Entry>());
  };
  const auto pop = [] {
    std::pop_heap(nearest_first.begin(), nearest_first.end(), std::greater<Entry>());
    nearest_first.pop_back();
  };
  for (int f = 0; f < 7; ++f) push(facets[f].offset, f);

  thread_local Eigen::Matrix<double, 1, Eigen::Dynamic> heights;
  heights.resize(1, points.cols());
  for (int iteration = 0; iteration < 10000 && !nearest_first.empty(); ++iteration) {
    const int nearest = nearest_first.front().second;
    if (!facets[nearest].alive) {
      pop();
      continue;
    }
    if (facets[nearest].offset > stop_above) {
      // Every facet of the polytope is at least this far: so is the hull's boundary.
      return NearestFacet{facets[nearest].offset, facets[nearest].normal, true};
    }
    Eigen::Index apex = 0;
    heights.noalias() = facets[nearest].normal.transpose() * points;
    const double support = heights.maxCoeff(&apex);
    if (support - facets[nearest].offset <= polytope.tolerance()) {
      if (!facets[nearest].exact) {
        // The answer's plane from its own vertices, as qhull computes it; the search goes
        // on should that plane differ (it moves by roundoff only).
        if (!polytope.make_exact(nearest)) return std::nullopt;
        pop();
        push(facets[nearest].offset, nearest);
        continue;
      }
      return NearestFacet{facets[nearest].offset, facets[nearest].normal};
    }
    if (!polytope.add(static_cast<int>(apex), nearest)) return std::nullopt;
    for (int f : polytope.created()) push(facets[f].offset, f);
  }
  return std::nullopt;
}

std::optional<WholeHull> whole_hull(const Points& points) {
  // One polytope per thread, reused: its facets and tables keep their memory between calls
  // (fresh megabytes per hull cost more in page faults than the hull itself).
  thread_local Polytope polytope;
  if (!polytope.start(points, true)) return std::nullopt;
  std::vector<Facet>& facets = polytope.facets();
  const double tolerance = polytope.tolerance();
  const int count = static_cast<int>(points.cols());

  // Quickhull's outside sets, as one owner per point: a point beyond some live facet belongs
  // to one such facet (the first found) with its height above it; the others are inside the
  // polytope (vertices too) and never looked at again. The point highest above its facet
  // goes next (fewer facets made on the way than in quickhull's facet order).
  std::vector<int> owner(count, -1);
  std::vector<double> height(count, 0.0);
  const auto assign = [&](int point, const std::vector<int>& candidates) {
    const Point p = points.col(point);
    owner[point] = -1;
    for (int f : candidates) {
      const double h = polytope.height(f, p);
      if (h <= tolerance) continue;
      owner[point] = f;
      height[point] = h;
      return;
    }
  };
  const std::vector<int> first = {0, 1, 2, 3, 4, 5, 6};
  for (int i = 0; i < count; ++i) assign(i, first);
  // The points that are no vertex, for the last check: the simplex's (facets 0 and 1 hold
  // all seven) and the apexes are.
  std::vector<char> vertex(count, 0);
  for (int f = 0; f < 2; ++f) {
    for (int v : facets[f].vertices) vertex[v] = 1;
  }
  std::vector<int> orphans(count);
  for (int step = 0;; ++step) {
    if (step > count) return std::nullopt;  // each point is added once at most
    int apex = -1;
    for (int i = 0; i < count; ++i) {
      if (owner[i] >= 0 && (apex < 0 || height[i] > height[apex])) apex = i;
    }
    if (apex < 0) break;
    if (!polytope.add(apex, owner[apex])) return std::nullopt;
    owner[apex] = -1;
    vertex[apex] = 1;
    // The points of the facets that died go to the new facets they are beyond, or inside.
    // (Gathered by selects: which died is as good as random.)
    int orphan_count = 0;
    for (int i = 0; i < count; ++i) {
      orphans[orphan_count] = i;
      orphan_count += owner[i] >= 0 && !facets[std::max(owner[i], 0)].alive;
    }
    for (int o = 0; o < orphan_count; ++o) assign(orphans[o], polytope.created());
  }

  // Local convexity at every ridge (the vertex of each neighbour not on the ridge beneath the
  // facet) with the closed surface makes it the boundary of a convex polytope, if it does not
  // fold back on itself (a surface that wraps around an interior dent is locally convex too):
  // then every cone from the interior point is positive in the coherent orientation, and the
  // oriented sum of the cones equals the sum of their sizes. Roundoff can break the first by
  // the tolerance, the second by about 1e-15 relative; more means a broken surface (a fold
  // once came from a degenerate real grasp), and qhull answers. The cones' signs are the
  // determinants' (Facet::content carries them: the ratio's sign flips where a new facet
  // folds over the one it replaces).
  WholeHull hull;
  hull.volume = 0.0;
  double oriented_volume = 0.0;
  int nearest = -1;
  for (int f = 0; f < static_cast<int>(facets.size()); ++f) {
    const Facet& facet = facets[f];
    if (!facet.alive) continue;
    // Each ridge once, either side tells: the slots whose neighbour comes later, gathered
    // by selects (which do is as good as random: a branch on each mispredicts half the time).
    std::array<int, 6> later{};
    int laters = 0;
    for (int k = 0; k < 6; ++k) {
      later[laters] = facet.neighbours[k];
      laters += facet.neighbours[k] >= f;
    }
    for (int i = 0; i < laters; ++i) {
      // The neighbour's vertex off the shared ridge sits in the slot that names f; the plain
      // loop where not exactly one slot does (a broken surface).
      const Facet& neighbour = facets[later[i]];
      const SlotNaming slot = slot_naming(neighbour.neighbours, f);
      if (slot.count == 1) {
        if (polytope.height(f, points.col(neighbour.vertices[slot.first])) > 1e3 * tolerance) {
          return std::nullopt;
        }
        continue;
      }
      for (int j = 0; j < 6; ++j) {
        if (neighbour.neighbours[j] == f &&
            polytope.height(f, points.col(neighbour.vertices[j])) > 1e3 * tolerance) {
          return std::nullopt;
        }
      }
    }
    // The cone from the interior point, oriented (> 0 unless folded).
    const double cone = facet.content * polytope.depth(facet) / 720.0;
    hull.volume += std::abs(cone);
    oriented_volume += cone;
    ++hull.facets;
    if (nearest < 0 || facet.offset < facets[nearest].offset) nearest = f;
  }
  if (nearest < 0 || !std::isfinite(hull.volume) || !(hull.volume > 0.0)) return std::nullopt;
  if (!(std::abs(oriented_volume) >= (1.0 - 1e-12) * hull.volume)) return std::nullopt;  // folded
  // A convex polytope whose vertices are points: the hull if it holds the other points too.
  // Each step gives the points beyond facets that die only to the new facets; should roundoff
  // leave a surface that is not convex where they meet the old ones, a point beneath the new
  // facets but beyond an old one would be lost (percents of volume, and no other check fails:
  // seen with planes moved by 1e-13 of the scale). So every point that is no vertex (few:
  // most are) must lie beneath every facet.
  for (int i = 0; i < count; ++i) {
    if (vertex[i]) continue;
    const Point p = points.col(i);
    for (const Facet& facet : facets) {
      if (facet.alive && facet.normal.dot(p) - facet.offset > 1e2 * tolerance) return std::nullopt;
    }
  }
  if (!polytope.make_exact(nearest)) return std::nullopt;
  hull.nearest = NearestFacet{facets[nearest].offset, facets[nearest].normal};
  hull.created = polytope.made();
  return hull;
}

}  // namespace primgrasp::detail
