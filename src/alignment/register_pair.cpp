#include "shapeprint/alignment/register_pair.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/RobustKernel.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Random.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "single_threaded_openmp.h"

namespace shapeprint {
namespace {

namespace reg = open3d::pipelines::registration;
using open3d::geometry::PointCloud;

struct Prepared {
  std::shared_ptr<PointCloud> cloud;  // downsampled, with normals
  std::shared_ptr<reg::Feature> features;
  std::vector<std::size_t> hinted;  // indices into cloud
};

Prepared prepare(const Surface& s, const std::vector<bool>& region, const RegistrationOptions& o,
                 bool features = true) {
  PointCloud full;
  full.points_ = s.vertices;
  if (s.normals.size() == s.vertices.size()) full.normals_ = s.normals;
  Prepared p;
  p.cloud = full.VoxelDownSample(o.voxel_size);
  if (!p.cloud->HasNormals())
    p.cloud->EstimateNormals(
        open3d::geometry::KDTreeSearchParamHybrid(o.normal_radius * o.voxel_size, 30));
  p.cloud->NormalizeNormals();
  if (!features) return p;
  p.features = reg::ComputeFPFHFeature(
      *p.cloud, open3d::geometry::KDTreeSearchParamHybrid(o.feature_radius * o.voxel_size, 100));
  if (region.size() == s.vertices.size()) {
    // A downsampled point is hinted when the input point nearest to it is.
    const open3d::geometry::KDTreeFlann tree(full);
    std::vector<int> nearest(1);
    std::vector<double> d2(1);
    for (std::size_t i = 0; i < p.cloud->points_.size(); ++i)
      if (tree.SearchKNN(p.cloud->points_[i], 1, nearest, d2) > 0 && region[nearest[0]])
        p.hinted.push_back(i);
  }
  return p;
}

/// The sub-cloud and its features at `indices`.
std::pair<std::shared_ptr<PointCloud>, reg::Feature> select(
    const Prepared& p, const std::vector<std::size_t>& indices) {
  reg::Feature f;
  f.Resize(static_cast<int>(p.features->Dimension()), static_cast<int>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k)
    f.data_.col(k) = p.features->data_.col(indices[k]);
  return {p.cloud->SelectByIndex(indices), f};
}

/// Both ways, the largest share of one cloud's points (moved by `source_to_target` or its inverse)
/// in the free space of the other's scanners.
double worst_free_space_violation(const Prepared& s, const Prepared& t, const Surface& source,
                                  const Surface& target,
                                  const std::vector<ScannerView>& source_views,
                                  const std::vector<ScannerView>& target_views,
                                  const Eigen::Matrix4d& source_to_target, double tolerance) {
  double worst = 0;
  if (!target_views.empty()) {
    const std::vector<Eigen::Vector3d> points = transformed(s.cloud->points_, source_to_target);
    const std::vector<Eigen::Vector3d> normals = rotated(s.cloud->normals_, source_to_target);
    for (const ScannerView& v : target_views)
      worst = std::max(worst, free_space_violation(points, target, v, tolerance, normals));
  }
  if (!source_views.empty()) {
    const Eigen::Matrix4d back = source_to_target.inverse();
    const std::vector<Eigen::Vector3d> points = transformed(t.cloud->points_, back);
    const std::vector<Eigen::Vector3d> normals = rotated(t.cloud->normals_, back);
    for (const ScannerView& v : source_views)
      worst = std::max(worst, free_space_violation(points, source, v, tolerance, normals));
  }
  return worst;
}

/// The two inputs of a registration, as given.
struct Clouds {
  const Surface& source;
  const Surface& target;
  const std::vector<ScannerView>& source_views;
  const std::vector<ScannerView>& target_views;
};

/// PairRegistration::stability of the partners `pairs` at `source_to_target`.
double pose_stability(const PointCloud& source, const PointCloud& target,
                      const open3d::pipelines::registration::CorrespondenceSet& pairs,
                      const Eigen::Matrix4d& source_to_target) {
  if (pairs.size() < 6) return 0.0;
  const Eigen::Matrix3d rotation = source_to_target.topLeftCorner<3, 3>();
  const Eigen::Vector3d shift = source_to_target.topRightCorner<3, 1>();
  std::vector<Eigen::Vector3d> points(pairs.size());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    centre += points[k] = rotation * source.points_[pairs[k][0]] + shift;
  centre /= static_cast<double>(pairs.size());
  double spread = 0;
  for (const Eigen::Vector3d& x : points) spread += (x - centre).squaredNorm();
  spread = std::sqrt(spread / static_cast<double>(pairs.size()));
  if (!(spread > 0)) return 0.0;
  Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Vector3d& n = target.normals_[pairs[k][1]];
    Eigen::Matrix<double, 6, 1> row;
    row << ((points[k] - centre) / spread).cross(n), n;
    normal_matrix += row * row.transpose();
  }
  const Eigen::Matrix<double, 6, 1> eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(normal_matrix,
                                                                 Eigen::EigenvaluesOnly)
          .eigenvalues();
  return eigenvalues[5] > 0 ? eigenvalues[0] / eigenvalues[5] : 0.0;
}

/// The acceptance test of the pose `transformation` (without the free-space part).
PairRegistration check_pose(const Prepared& s, const Prepared& t,
                            const Eigen::Matrix4d& transformation, const RegistrationOptions& o) {
  const double icp_distance = o.icp_distance * o.voxel_size;
  const reg::RegistrationResult check =
      reg::EvaluateRegistration(*s.cloud, *t.cloud, icp_distance, transformation);
  PairRegistration out;
  out.source_to_target = transformation;
  out.fitness = check.fitness_;
  out.rmse = check.inlier_rmse_;
  const Eigen::Matrix3d rotation = out.source_to_target.topLeftCorner<3, 3>();
  std::size_t agreeing = 0;
  for (const Eigen::Vector2i& pair : check.correspondence_set_)
    agreeing += (rotation * s.cloud->normals_[pair[0]]).dot(t.cloud->normals_[pair[1]]) > M_SQRT1_2;
  out.normal_agreement = check.correspondence_set_.empty()
                             ? 0.0
                             : static_cast<double>(agreeing) / check.correspondence_set_.size();
  out.stability =
      pose_stability(*s.cloud, *t.cloud, check.correspondence_set_, out.source_to_target);
  out.refusal = out.fitness < o.min_fitness                     ? Refusal::LowFitness
                : !(out.rmse <= o.max_rmse * o.voxel_size)      ? Refusal::HighRmse
                : out.normal_agreement < o.min_normal_agreement ? Refusal::NormalsDisagree
                : out.stability < o.min_stability               ? Refusal::Unstable
                                                                : Refusal::None;
  out.accepted = out.refusal == Refusal::None;
  return out;
}

/// Refines `guess` by point-to-plane ICP and applies the acceptance test.
PairRegistration refine_and_check(const Prepared& s, const Prepared& t, const Clouds& clouds,
                                  const Eigen::Matrix4d& guess, const RegistrationOptions& o) {
  auto icp = [&](const Eigen::Matrix4d& from, const reg::TransformationEstimationPointToPlane& e) {
    return reg::RegistrationICP(*s.cloud, *t.cloud, o.icp_distance * o.voxel_size, from, e,
                                reg::ICPConvergenceCriteria(1e-7, 1e-7, 60))
        .transformation_;
  };
  PairRegistration out =
      check_pose(s, t, icp(guess, reg::TransformationEstimationPointToPlane()), o);
  if (out.accepted && o.polish_width > 0) {
    const reg::TransformationEstimationPointToPlane tukey(
        std::make_shared<reg::TukeyLoss>(o.polish_width * o.voxel_size));
    PairRegistration polished = check_pose(s, t, icp(out.source_to_target, tukey), o);
    if (polished.accepted) out = polished;
  }
  if (out.accepted) {
    out.free_space_violation = worst_free_space_violation(
        s, t, clouds.source, clouds.target, clouds.source_views, clouds.target_views,
        out.source_to_target, o.free_space_tolerance * o.voxel_size);
    if (out.free_space_violation > o.max_free_space_violation) {
      out.accepted = false;
      out.refusal = Refusal::FreeSpace;
    }
  }
  return out;
}

/// Whether poses `a` and `b` differ by more than distinct_rotation_deg, or move `centre` more
/// than distinct_shift voxels apart.
bool distinct_poses(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b,
                    const Eigen::Vector3d& centre, const RegistrationOptions& o) {
  const Eigen::Matrix3d d = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  const double degrees = std::acos(std::clamp((d.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  const Eigen::Vector4d p = centre.homogeneous();
  return degrees > o.distinct_rotation_deg ||
         ((a * p) - (b * p)).norm() > o.distinct_shift * o.voxel_size;
}

}  // namespace

const char* to_string(Refusal refusal) {
  switch (refusal) {
    case Refusal::None:
      return "";
    case Refusal::LowFitness:
      return "fitness";
    case Refusal::HighRmse:
      return "rmse";
    case Refusal::NormalsDisagree:
      return "normals";
    case Refusal::Unstable:
      return "unstable";
    case Refusal::FreeSpace:
      return "free space";
    case Refusal::Ambiguous:
      return "ambiguous";
  }
  return "";
}

PairRegistration register_pair(const Surface& source, const Surface& target,
                               const std::vector<bool>& source_region,
                               const std::vector<bool>& target_region, const RegistrationOptions& o,
                               const std::optional<Eigen::Matrix4d>& initial_guess,
                               const std::vector<ScannerView>& source_views,
                               const std::vector<ScannerView>& target_views) {
  const Clouds clouds{source, target, source_views, target_views};
  const SingleThreadedOpenMP one_thread;
  const Prepared s = prepare(source, source_region, o);
  const Prepared t = prepare(target, target_region, o);
  std::optional<PairRegistration> guessed;
  if (initial_guess) {
    guessed = refine_and_check(s, t, clouds, *initial_guess, o);
    guessed->used_guess = true;
    if (guessed->accepted && guessed->fitness >= o.confident_fitness && !(o.ambiguity_ratio > 0))
      return *guessed;
  }
  const bool used_hints =
      s.hinted.size() >= o.min_hint_points && t.hinted.size() >= o.min_hint_points;
  auto all = [](const Prepared& p) {
    std::vector<std::size_t> v(p.cloud->points_.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
    return v;
  };
  const auto [s_cloud, s_features] = select(s, used_hints ? s.hinted : all(s));
  const auto [t_cloud, t_features] = select(t, used_hints ? t.hinted : all(t));

  const double ransac_distance = o.ransac_distance * o.voxel_size;
  const reg::CorrespondenceCheckerBasedOnEdgeLength edges(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance distance(ransac_distance);
  reg::RegistrationResult global;
  {
    // Open3D's RANSAC draws from one global generator: seed it and keep others out meanwhile.
    static std::mutex generator;
    const std::lock_guard<std::mutex> lock(generator);
    open3d::utility::random::Seed(o.seed);
    global = reg::RegistrationRANSACBasedOnFeatureMatching(
        *s_cloud, *t_cloud, s_features, t_features, true, ransac_distance,
        reg::TransformationEstimationPointToPoint(false), 3, {edges, distance},
        reg::RANSACConvergenceCriteria(o.ransac_iterations, o.ransac_confidence));
  }
  PairRegistration out = refine_and_check(s, t, clouds, global.transformation_, o);
  out.used_hints = used_hints;
  if (!guessed || !guessed->accepted) return out;
  if (!out.accepted) return *guessed;
  // Both passed. A confident guess is kept; one that passed with little overlap may have laid a
  // symmetric part onto its twin, and the pose that fits more of the source wins. Either way, a
  // distinct pose that fits about as well as the one kept makes the pair ambiguous.
  const bool keep_guess =
      guessed->fitness >= o.confident_fitness || !(out.fitness > guessed->fitness);
  PairRegistration& kept = keep_guess ? *guessed : out;
  const PairRegistration& other = keep_guess ? out : *guessed;
  if (distinct_poses(kept.source_to_target, other.source_to_target, s.cloud->GetCenter(), o)) {
    kept.alternative_fitness = other.fitness;
    if (o.ambiguity_ratio > 0 && other.fitness >= o.ambiguity_ratio * kept.fitness) {
      kept.accepted = false;
      kept.refusal = Refusal::Ambiguous;
    }
  }
  return kept;
}

double pose_confidence(const PairRegistration& r, const RegistrationOptions& o) {
  if (!r.accepted) return 0.0;
  auto share = [](double x) { return std::clamp(x, 0.0, 1.0); };
  double c = share((r.fitness - o.min_fitness) / (1 - o.min_fitness));
  c = std::min(c, share(1 - r.rmse / (o.max_rmse * o.voxel_size)));
  c = std::min(c,
               share((r.normal_agreement - o.min_normal_agreement) / (1 - o.min_normal_agreement)));
  if (o.min_stability > 0) c = std::min(c, share(std::log10(r.stability / o.min_stability)));
  if (o.max_free_space_violation > 0)
    c = std::min(c, share(1 - r.free_space_violation / o.max_free_space_violation));
  if (r.alternative_fitness > 0 && o.ambiguity_ratio > 0)
    c = std::min(c, share((1 - r.alternative_fitness / r.fitness) / (1 - o.ambiguity_ratio)));
  return c;
}

PairRegistration check_guess(const Surface& source, const Surface& target,
                             const RegistrationOptions& o, const Eigen::Matrix4d& guess,
                             const std::vector<ScannerView>& source_views,
                             const std::vector<ScannerView>& target_views) {
  const Clouds clouds{source, target, source_views, target_views};
  const SingleThreadedOpenMP one_thread;
  const Prepared s = prepare(source, {}, o, false);
  const Prepared t = prepare(target, {}, o, false);
  PairRegistration out = refine_and_check(s, t, clouds, guess, o);
  out.used_guess = true;
  return out;
}

}  // namespace shapeprint
