#include "shapeprint/alignment/verify_overlap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

struct Match {
  Eigen::Vector3d a, b, na, nb;
  int components;
};

/// The rotation taking the frame (p -> q, n) on A onto the same frame on B, or nothing when the
/// two matches cannot correspond (their distance or angles differ by more than the tolerances).
bool motion_from_pair(const Match& x, const Match& y, double tolerance, double cos_angle,
                      Eigen::Matrix3d& rotation, Eigen::Vector3d& translation) {
  const Eigen::Vector3d da = y.a - x.a, db = y.b - x.b;
  const double la = da.norm(), lb = db.norm();
  if (std::abs(la - lb) > tolerance || la < 2 * tolerance) return false;
  const Eigen::Vector3d ua = da / la, ub = db / lb;
  // The normals keep their angles to the line joining the centres (within the normal tolerance).
  const double sin_angle = std::sqrt(1 - cos_angle * cos_angle);
  if (std::abs(ua.dot(x.na) - ub.dot(x.nb)) > sin_angle ||
      std::abs(ua.dot(y.na) - ub.dot(y.nb)) > sin_angle)
    return false;
  auto frame = [](const Eigen::Vector3d& u, const Eigen::Vector3d& n, Eigen::Matrix3d& f) {
    Eigen::Vector3d z = n - n.dot(u) * u;
    if (z.norm() < 1e-3) return false;  // normal along the line: the roll is unknown
    z.normalize();
    f.col(0) = u;
    f.col(1) = z.cross(u);
    f.col(2) = z;
    return true;
  };
  Eigen::Matrix3d fa, fb;
  if (!frame(ua, x.na, fa) || !frame(ub, x.nb, fb)) return false;
  rotation = fb * fa.transpose();
  translation = x.b - rotation * x.a;
  return true;
}

struct Consensus {
  int components = 0;
  std::vector<std::size_t> inliers;
};

Consensus consensus(const std::vector<Match>& m, const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
                    double tolerance, double cos_angle) {
  Consensus c;
  const double t2 = tolerance * tolerance;
  for (std::size_t i = 0; i < m.size(); ++i)
    if ((r * m[i].a + t - m[i].b).squaredNorm() <= t2 && (r * m[i].na).dot(m[i].nb) >= cos_angle) {
      c.components += m[i].components;
      c.inliers.push_back(i);
    }
  return c;
}

Consensus best_consensus(const std::vector<Match>& m, const VerifyOptions& o, double cos_angle,
                         ElementRng& rng, Eigen::Matrix4d& motion) {
  Consensus best;
  motion = Eigen::Matrix4d::Identity();
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  for (int k = 0; k < o.iterations; ++k) {
    const std::size_t i = rng() % m.size(), j = rng() % m.size();
    if (i == j || !motion_from_pair(m[i], m[j], o.tolerance, cos_angle, r, t)) continue;
    Consensus c = consensus(m, r, t, o.tolerance, cos_angle);
    if (c.components > best.components ||
        (c.components == best.components && c.inliers.size() > best.inliers.size())) {
      best = std::move(c);
      motion.topLeftCorner<3, 3>() = r;
      motion.topRightCorner<3, 1>() = t;
    }
  }
  return best;
}

/// A fingerprint's distinct winning shingles: centres, unit normals and signatures.
struct Centres {
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<std::uint64_t> hashes;
};

Centres distinct_centres(const Fingerprint& f) {
  Centres c;
  std::unordered_set<std::uint32_t> seen;
  for (const MinHashEntry& e : f.entries)
    if (seen.insert(e.shingle).second) {
      c.points.push_back(e.centre.cast<double>());
      c.normals.push_back(e.normal.cast<double>().normalized());
      c.hashes.push_back(e.hash);
    }
  return c;
}

/// Every pair of shingles with one signature, leaving out signatures that many shingles of both
/// sides carry (common codes: a flat or spherical patch matches anywhere, and a plane's every
/// shingle would pair with every other).
std::vector<Match> equal_signatures(const Centres& a, const Centres& b) {
  constexpr std::size_t kMaxPairsPerSignature = 16;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> on_a, on_b;
  for (std::size_t i = 0; i < a.hashes.size(); ++i) on_a[a.hashes[i]].push_back(i);
  for (std::size_t j = 0; j < b.hashes.size(); ++j) on_b[b.hashes[j]].push_back(j);
  std::vector<Match> m;
  for (std::size_t i = 0; i < a.hashes.size(); ++i) {
    const auto it = on_b.find(a.hashes[i]);
    if (it == on_b.end() || it->second.size() * on_a[a.hashes[i]].size() > kMaxPairsPerSignature)
      continue;
    for (std::size_t j : it->second)
      m.push_back({a.points[i], b.points[j], a.normals[i], b.normals[j], 1});
  }
  return m;
}

struct Hypothesis {
  Eigen::Matrix4d motion;
  int support;
};

/// Distinct motions (apart by 0.1 radian or, at A's centroid, by 3 tolerances) that two matches
/// propose, the best supported first.
std::vector<Hypothesis> hypotheses(const std::vector<Match>& m, const Eigen::Vector3d& centroid,
                                   double tolerance, double cos_angle, int iterations,
                                   ElementRng& rng) {
  std::vector<Hypothesis> out;
  if (m.size() < kMinMotionInliers) return out;
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  for (int k = 0; k < iterations; ++k) {
    const std::size_t i = rng() % m.size(), j = rng() % m.size();
    if (i == j || !motion_from_pair(m[i], m[j], tolerance, cos_angle, r, t)) continue;
    const int support = consensus(m, r, t, tolerance, cos_angle).components;
    if (support < static_cast<int>(kMinMotionInliers)) continue;
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    motion.topLeftCorner<3, 3>() = r;
    motion.topRightCorner<3, 1>() = t;
    const Eigen::Vector3d moved = r * centroid + t;
    auto same = [&](const Hypothesis& h) {
      const Eigen::Matrix3d d = h.motion.topLeftCorner<3, 3>().transpose() * r;
      return (d.trace() - 1) / 2 > std::cos(0.1) &&
             (h.motion.topLeftCorner<3, 3>() * centroid + h.motion.topRightCorner<3, 1>() - moved)
                     .norm() < 3 * tolerance;
    };
    const auto twin = std::find_if(out.begin(), out.end(), same);
    if (twin == out.end())
      out.push_back({motion, support});
    else if (support > twin->support)
      *twin = {motion, support};
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Hypothesis& x, const Hypothesis& y) { return x.support > y.support; });
  return out;
}

constexpr double kPartnerNormalCos = 0.7;  // normals within about 45 degrees

/// The nearest of the grid's points within `radius` of p that `accept` takes (-1 when none;
/// ties by index, so that a result repeats).
template <class Accept>
int nearest_partner(const PointGrid& grid, const Eigen::Vector3d& p, double radius,
                    Accept&& accept) {
  int best = -1;
  double best_d2 = radius * radius;
  grid.visit_ball(p, radius, [&](int j, double d2) {
    if ((d2 < best_d2 || (d2 == best_d2 && j < best)) && accept(j)) best_d2 = d2, best = j;
  });
  return best;
}

/// Point-to-point ICP of a's centres onto b's from `motion` (partners within `distance` whose
/// normals agree).
Eigen::Matrix4d centre_icp(const Centres& a, const Centres& b, const PointGrid& grid_b,
                           Eigen::Matrix4d motion, double distance, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Matrix3d r = motion.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = motion.topRightCorner<3, 1>();
    std::vector<std::pair<std::size_t, int>> pairs;
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      const Eigen::Vector3d n = r * a.normals[i];
      const int j = nearest_partner(grid_b, r * a.points[i] + t, distance,
                                    [&](int k) { return n.dot(b.normals[k]) > kPartnerNormalCos; });
      if (j >= 0) pairs.push_back({i, j});
    }
    if (pairs.size() < kMinMotionInliers) break;
    Eigen::Matrix3Xd from(3, pairs.size()), to(3, pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k)
      from.col(k) = a.points[pairs[k].first], to.col(k) = b.points[pairs[k].second];
    motion = Eigen::umeyama(from, to, false);
  }
  return motion;
}

/// The share of a's centres that `motion` lays onto b's surface.
double share_on(const Centres& a, const Centres& b, const PointGrid& grid_b,
                const Eigen::Matrix4d& motion, double partner, double plane) {
  if (a.points.empty()) return 0.0;
  const Eigen::Matrix3d r = motion.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = motion.topRightCorner<3, 1>();
  std::size_t on = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const Eigen::Vector3d q = r * a.points[i] + t;
    const int j = nearest_partner(grid_b, q, partner, [](int) { return true; });
    on += j >= 0 && (r * a.normals[i]).dot(b.normals[j]) > kPartnerNormalCos &&
          std::abs((q - b.points[j]).dot(b.normals[j])) <= plane;
  }
  return static_cast<double>(on) / a.points.size();
}

/// verified_surface_overlap with the two in the order given.
SurfaceOverlap measure_surface_overlap(const Fingerprint& a, const Fingerprint& b,
                                       const SurfaceOverlapOptions& options) {
  const double delta = a.params.sampling.delta;
  if (!(delta > 0)) throw std::invalid_argument("verification needs a positive sample spacing");
  const Centres ca = distinct_centres(a), cb = distinct_centres(b);
  SurfaceOverlap out;
  const std::vector<Match> matches = equal_signatures(ca, cb);
  out.matches = matches.size();
  if (ca.points.empty() || cb.points.empty()) return out;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : ca.points) centroid += p;
  centroid /= static_cast<double>(ca.points.size());
  // The consensus's tolerances: matched shingles of two samplings sit up to a spacing apart.
  ElementRng rng(options.seed);
  std::vector<Hypothesis> motions = hypotheses(
      matches, centroid, 2 * delta, std::cos(VerifyOptions{}.max_normal_angle_deg * M_PI / 180),
      options.iterations, rng);
  if (motions.size() > static_cast<std::size_t>(std::max(0, options.motions)))
    motions.resize(std::max(0, options.motions));
  out.motions = motions.size();
  const PointGrid grid_a(ca.points, 2 * delta), grid_b(cb.points, 2 * delta);
  const double partner = options.partner_distance * delta, plane = options.plane_distance * delta;
  for (const Hypothesis& h : motions) {
    const Eigen::Matrix4d motion =
        centre_icp(ca, cb, grid_b, h.motion, options.icp_distance * delta, options.icp_iterations);
    const double share = std::min(share_on(ca, cb, grid_b, motion, partner, plane),
                                  share_on(cb, ca, grid_a, motion.inverse(), partner, plane));
    if (share > out.overlap) out.overlap = share, out.a_to_b = motion;
  }
  return out;
}

/// Whether a comes first in an order that depends only on the fingerprints' content (their
/// entries' keys, then centres and normals), so that a pair is measured one way whichever
/// order it is given in.
bool comes_first(const Fingerprint& a, const Fingerprint& b) {
  auto key = [](const MinHashEntry& e) {
    return std::make_tuple(e.hash, e.occurrence, e.centre.x(), e.centre.y(), e.centre.z(),
                           e.normal.x(), e.normal.y(), e.normal.z());
  };
  return std::lexicographical_compare(
      a.entries.begin(), a.entries.end(), b.entries.begin(), b.entries.end(),
      [&](const MinHashEntry& x, const MinHashEntry& y) { return key(x) < key(y); });
}

}  // namespace

VerifiedOverlap verify_matches(const OverlapHints& hints, const VerifyOptions& options) {
  VerifyOptions o = options;
  if (!(o.tolerance > 0)) o.tolerance = 2 * hints.sample_spacing;
  if (!(o.tolerance > 0)) throw std::invalid_argument("verification needs a positive tolerance");
  VerifiedOverlap out;
  out.resemblance = hints.resemblance;
  out.matches = hints.matches.size();
  std::vector<Match> m;
  for (const MatchedShingle& x : hints.matches)
    m.push_back({x.centre_a.cast<double>(), x.centre_b.cast<double>(),
                 x.normal_a.cast<double>().normalized(), x.normal_b.cast<double>().normalized(),
                 static_cast<int>(x.components)});
  if (m.size() < kMinMotionInliers) return out;
  const double cos_angle = std::cos(o.max_normal_angle_deg * M_PI / 180);
  ElementRng rng(o.seed);
  Eigen::Matrix4d best_motion;
  Consensus best = best_consensus(m, o, cos_angle, rng, best_motion);
  int chance = 0;
  if (o.subtract_chance) {
    // The same search with the correspondences broken (B's side shuffled), keeping the number
    // and spread of the matches: what chance alone explains.
    std::vector<Match> shuffled = m;
    for (std::size_t k = shuffled.size() - 1; k > 0; --k) {
      const std::size_t l = rng() % (k + 1);
      std::swap(shuffled[k].b, shuffled[l].b);
      std::swap(shuffled[k].nb, shuffled[l].nb);
    }
    Eigen::Matrix4d unused;
    chance = best_consensus(shuffled, o, cos_angle, rng, unused).components;
  }
  if (best.inliers.size() < kMinMotionInliers) return out;
  // Refit to the inliers (least squares); kept when it explains at least as much.
  Eigen::Matrix3Xd from(3, best.inliers.size()), to(3, best.inliers.size());
  for (std::size_t k = 0; k < best.inliers.size(); ++k)
    from.col(k) = m[best.inliers[k]].a, to.col(k) = m[best.inliers[k]].b;
  const Eigen::Matrix4d fit = Eigen::umeyama(from, to, false);
  Consensus refined =
      consensus(m, fit.topLeftCorner<3, 3>(), fit.topRightCorner<3, 1>(), o.tolerance, cos_angle);
  if (refined.components >= best.components && refined.inliers.size() >= kMinMotionInliers) {
    best = std::move(refined);
    best_motion = fit;
  }
  out.a_to_b = best_motion;
  out.inliers = best.inliers.size();
  out.inlier_matches = best.inliers;
  out.inlier_components = best.components;
  out.chance_components = chance;
  out.verified = hints.resemblance.m > 0 ? std::max(0, best.components - chance) /
                                               static_cast<double>(hints.resemblance.m)
                                         : 0.0;
  return out;
}

VerifiedOverlap verify_overlap(const Fingerprint& a, const Fingerprint& b,
                               const VerifyOptions& options) {
  return verify_matches(overlap_hints(a, b), options);
}

SurfaceOverlap verified_surface_overlap(const Fingerprint& a, const Fingerprint& b,
                                        const SurfaceOverlapOptions& options) {
  estimate_resemblance(a, b);  // IncompatibleError when they cannot be compared
  for (const Fingerprint* f : {&a, &b})
    if (!f->has_locations)
      throw IncompatibleError("fingerprint '" + f->name +
                              "' holds no shingle locations (it comes from a keys-only store)");
  if (comes_first(b, a)) {
    SurfaceOverlap swapped = measure_surface_overlap(b, a, options);
    swapped.a_to_b = swapped.a_to_b.inverse().eval();
    return swapped;
  }
  return measure_surface_overlap(a, b, options);
}

}  // namespace shapeprint
