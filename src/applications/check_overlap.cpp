#include "shapeprint/applications/check_overlap.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

#include "shapeprint/alignment/aligned_overlaps.h"
#include "shapeprint/alignment/free_space.h"
#include "shapeprint/applications/motion_json.h"
#include "shapeprint/geometry/points_near.h"
#include "shapeprint/pipeline/parameters.h"

namespace shapeprint {
namespace {

OverlapRegion region_of(const Surface& surface, const std::vector<MatchedShingle>& all,
                        const std::vector<MatchedShingle>& consistent, bool side_a, double rho) {
  OverlapRegion r;
  r.consistent = points_near(surface.vertices, matched_centres(consistent, side_a), rho);
  r.matched = points_near(surface.vertices, matched_centres(all, side_a), rho);
  std::size_t inside = 0;
  for (bool in : r.consistent) inside += in;
  r.share = static_cast<double>(inside) / std::max<std::size_t>(1, r.consistent.size());
  return r;
}

nlohmann::json pair_list(const std::vector<MatchedShingle>& matches) {
  nlohmann::json list = nlohmann::json::array();
  for (const MatchedShingle& m : matches)
    list.push_back({{"a", {m.centre_a.x(), m.centre_a.y(), m.centre_a.z()}},
                    {"b", {m.centre_b.x(), m.centre_b.y(), m.centre_b.z()}}});
  return list;
}

}  // namespace

nlohmann::json to_json(const OverlapCheck& check, const std::string& a, const std::string& b) {
  const OverlapHints& hints = check.hints;
  nlohmann::json out = {{"a", a},
                        {"b", b},
                        {"resemblance", hints.resemblance.resemblance},
                        {"matches", hints.resemblance.matches},
                        {"m", hints.resemblance.m},
                        {"pairs", pair_list(hints.matches)},
                        {"consistent_pairs", pair_list(check.consistent)},
                        {"verified", check.surface.overlap},
                        {"verified_transform", motion_to_json(check.surface.a_to_b)},
                        {"verified_transform_trusted", trusts_motion(check.surface)},
                        {"consensus", check.verified.verified},
                        {"consensus_pairs", check.verified.inliers},
                        {"transform", motion_to_json(check.verified.a_to_b)}};
  if (check.checked) {
    out["checked"] = checked_fitness(check);
    out["checked_transform"] = motion_to_json(check.checked->source_to_target);
  }
  if (check.registered) {
    out["registered"] = registered_fitness(check);
    out["registered_transform"] = motion_to_json(check.registered->source_to_target);
    out["registered_refusal"] = to_string(check.registered->refusal);
    out["registered_overlap"] = check.registered_overlap;
    out["evidence"] = overlap_evidence(check);
  }
  if (check.region_a) out["region_fraction_a"] = check.region_a->share;
  if (check.region_b) out["region_fraction_b"] = check.region_b->share;
  return out;
}

OverlapCheck check_overlap(const Fingerprint& a, const Fingerprint& b, const Surface* surface_a,
                           const Surface* surface_b, const OverlapCheckOptions& options) {
  OverlapCheck out;
  out.hints = overlap_hints(a, b);
  out.verified = verify_matches(out.hints, options.verify);
  if (options.measure_surface) out.surface = verified_surface_overlap(a, b, options.surface);
  const double rho = a.params.shingles.rho;
  if (surface_a && surface_b) {
    RegistrationOptions registration = options.registration;
    if (!(registration.voxel_size > 0))
      registration.voxel_size = default_voxel_size(std::vector<Surface>{*surface_a, *surface_b});
    const bool motion = out.verified.inliers >= kMinMotionInliers;
    const Surface cloud_a =
        motion || options.register_shapes ? as_oriented_cloud(*surface_a) : Surface{};
    const Surface cloud_b =
        motion || options.register_shapes ? as_oriented_cloud(*surface_b) : Surface{};
    if (motion)
      out.checked = check_guess(cloud_a, cloud_b, registration, out.verified.a_to_b,
                                own_view(*surface_a), own_view(*surface_b));
    if (options.register_shapes) {
      out.registered = register_pair(
          cloud_a, cloud_b,
          points_near(cloud_a.vertices, matched_centres(out.hints.matches, true), rho),
          points_near(cloud_b.vertices, matched_centres(out.hints.matches, false), rho),
          registration, motion ? std::optional<Eigen::Matrix4d>(out.verified.a_to_b) : std::nullopt,
          own_view(*surface_a), own_view(*surface_b));
      if (out.registered->accepted) {
        const auto shares = aligned_overlaps(
            {cloud_a, cloud_b}, {out.registered->source_to_target, Eigen::Matrix4d::Identity()},
            {{0, 1}}, registration.voxel_size, registration.icp_distance * registration.voxel_size);
        out.registered_overlap = std::min(shares[0][1], shares[1][0]);
      }
    }
  }
  out.consistent = consistent_matches(out.hints.matches, rho / 2);
  if (options.regions) {
    if (surface_a)
      out.region_a = region_of(*surface_a, out.hints.matches, out.consistent, true, rho);
    if (surface_b)
      out.region_b = region_of(*surface_b, out.hints.matches, out.consistent, false, rho);
  }
  return out;
}

double checked_fitness(const OverlapCheck& check) {
  return check.checked && check.checked->accepted ? check.checked->fitness : 0.0;
}

double registered_fitness(const OverlapCheck& check) {
  return check.registered && check.registered->accepted ? check.registered->fitness : 0.0;
}

double overlap_evidence(const OverlapCheck& check) {
  return check.registered && check.registered->accepted ? check.registered_overlap
                                                        : check.verified.verified;
}

RegisteredMatrices registered_matrix(const std::vector<Fingerprint>& fingerprints,
                                     const std::vector<Surface>& shapes,
                                     OverlapCheckOptions options) {
  if (fingerprints.size() != shapes.size())
    throw std::invalid_argument("registered_matrix: one fingerprint per shape is needed");
  const std::size_t n = shapes.size();
  options.register_shapes = true;
  options.regions = false;
  options.measure_surface = false;  // the matrices use the registration and the consensus
  if (!(options.registration.voxel_size > 0) && n > 0)
    options.registration.voxel_size = default_voxel_size(shapes);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) pairs.push_back({i, j});
  RegisteredMatrices out{std::vector<std::vector<double>>(n, std::vector<double>(n, 1.0)),
                         std::vector<std::vector<double>>(n, std::vector<double>(n, 1.0))};
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    const auto [i, j] = pairs[k];
    const OverlapCheck check =
        check_overlap(fingerprints[i], fingerprints[j], &shapes[i], &shapes[j], options);
    out.fitness[i][j] = out.fitness[j][i] = registered_fitness(check);
    out.evidence[i][j] = out.evidence[j][i] = overlap_evidence(check);
  });
  return out;
}

std::vector<std::vector<double>> score_matrix(
    const std::vector<std::vector<Fingerprint>>& fingerprints, const std::vector<Surface>& shapes,
    MatrixScore score) {
  if (!needs_shapes(score)) return compare_matrix(fingerprints, score);
  std::vector<Fingerprint> single;
  for (const auto& scales : fingerprints) {
    if (scales.size() != 1)
      throw std::invalid_argument(std::string("--score ") + to_string(score) +
                                  " needs single-scale fingerprints: one --rho");
    single.push_back(scales[0]);
  }
  RegisteredMatrices both = registered_matrix(single, shapes);
  return std::move(score == MatrixScore::Evidence ? both.evidence : both.fitness);
}

}  // namespace shapeprint
