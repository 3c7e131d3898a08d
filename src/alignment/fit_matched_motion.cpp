#include "shapeprint/alignment/fit_matched_motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace shapeprint {
namespace {

using Points = Eigen::Matrix3Xd;

/// The reflection x -> -x applied before the rigid part of an improper motion.
const Eigen::Matrix4d kReflection = Eigen::Vector4d(-1, 1, 1, 1).asDiagonal();

struct Fit {
  Eigen::Matrix4d a_to_b = Eigen::Matrix4d::Identity();
  std::vector<int> inliers;
  double cost = std::numeric_limits<double>::infinity();
};

/// MSAC (Torr and Zisserman 2000): each match costs its squared residual, at most the
/// tolerance's, so of two motions fitting as many matches the closer one wins.
Fit evaluate(const Eigen::Matrix4d& t, const Points& a, const Points& b, double tolerance) {
  Fit fit;
  fit.a_to_b = t;
  fit.cost = 0;
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const Eigen::Vector3d shift = t.topRightCorner<3, 1>();
  const double cap = tolerance * tolerance;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const double squared = (r * a.col(i) + shift - b.col(i)).squaredNorm();
    fit.cost += std::min(squared, cap);
    if (squared <= cap) fit.inliers.push_back(static_cast<int>(i));
  }
  return fit;
}

/// The rigid motion (det +1) taking the `pick` columns of `a` onto those of `b`.
Eigen::Matrix4d rigid_fit(const Points& a, const Points& b, const std::vector<int>& pick) {
  Points pa(3, pick.size()), pb(3, pick.size());
  for (std::size_t k = 0; k < pick.size(); ++k) {
    pa.col(k) = a.col(pick[k]);
    pb.col(k) = b.col(pick[k]);
  }
  return Eigen::umeyama(pa, pb, false);
}

/// RANSAC for the rigid motion taking `a` onto `b`, then refitted to its inliers until they stay.
Fit best_rigid_fit(const Points& a, const Points& b, const MotionFitOptions& o) {
  Fit best;
  const int n = static_cast<int>(a.cols());
  if (n < 3) return best;
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int trial = 0; trial < o.trials; ++trial) {
    const int i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    // A triple too thin to fix a rotation within the tolerance says nothing.
    const double area = (a.col(j) - a.col(i)).cross(a.col(k) - a.col(i)).norm();
    if (area < 4 * o.tolerance * o.tolerance) continue;
    Fit fit = evaluate(rigid_fit(a, b, {i, j, k}), a, b, o.tolerance);
    if (fit.cost < best.cost) best = std::move(fit);
  }
  for (int round = 0; round < 5 && best.inliers.size() >= 3; ++round) {
    Fit refitted = evaluate(rigid_fit(a, b, best.inliers), a, b, o.tolerance);
    const bool same = refitted.inliers == best.inliers;
    if (refitted.cost <= best.cost) best = std::move(refitted);
    if (same) break;
  }
  // Matches off by a good part of the tolerance still pull the fit; the closest ones decide it.
  const Fit close = evaluate(best.a_to_b, a, b, 0.1 * o.tolerance);
  if (close.inliers.size() >= 3) {
    Fit refitted = evaluate(rigid_fit(a, b, close.inliers), a, b, o.tolerance);
    if (refitted.inliers.size() >= best.inliers.size()) best = std::move(refitted);
  }
  return best;
}

}  // namespace

MatchedMotion fit_matched_motion(const std::vector<MatchedShingle>& matches,
                                 const MotionFitOptions& options) {
  if (!(options.tolerance > 0))
    throw std::invalid_argument("the motion fit needs a positive tolerance");
  const std::vector<Eigen::Vector3d> centres_a = matched_centres(matches, true),
                                     centres_b = matched_centres(matches, false);
  Points a(3, centres_a.size()), b(3, centres_b.size()), reflected(3, centres_a.size());
  for (std::size_t i = 0; i < centres_a.size(); ++i) {
    a.col(i) = centres_a[i];
    b.col(i) = centres_b[i];
    reflected.col(i) = kReflection.topLeftCorner<3, 3>() * centres_a[i];
  }
  const Fit proper = best_rigid_fit(a, b, options);
  Fit improper = best_rigid_fit(reflected, b, options);
  improper.a_to_b = improper.a_to_b * kReflection;
  const int n_proper = static_cast<int>(proper.inliers.size()),
            n_improper = static_cast<int>(improper.inliers.size());
  MatchedMotion out;
  out.mirrored = n_improper > options.handedness_ratio * n_proper;
  const Fit& chosen = out.mirrored ? improper : proper;
  out.inliers = out.mirrored ? n_improper : n_proper;
  out.other_handedness_inliers = out.mirrored ? n_proper : n_improper;
  out.found = out.inliers >= options.min_inliers;
  if (out.found) out.a_to_b = chosen.a_to_b;
  return out;
}

}  // namespace shapeprint
