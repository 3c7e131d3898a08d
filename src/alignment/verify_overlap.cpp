#include "shapeprint/alignment/verify_overlap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

}  // namespace shapeprint
