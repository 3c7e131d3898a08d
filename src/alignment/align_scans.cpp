#include "shapeprint/alignment/align_scans.h"

#include <tbb/parallel_for.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/points_near.h"

namespace shapeprint {
namespace {

struct Group {
  std::vector<int> scans;
  std::vector<Eigen::Matrix4d> to_group;  // per member scan, into the group's frame
  Surface cloud;                          // every member's points in the group's frame
  Fingerprint fingerprint;                // in the group's frame
  bool alive = true;
  std::vector<ScannerView> views;  // where the members' scanners stood, in the group's frame
};

/// A pair of groups (or of their scans) that may overlap, ranked best first: by the fitness of
/// the consensus motion after ICP when that pose passes the acceptance test (check_guess), then
/// by the verified overlap (or the consensus, AlignmentOptions::rank_by_verified_overlap) and
/// the resemblance.
struct Candidate {
  double verified, resemblance;
  int a, b;                      // group ids, a < b
  int scan_a = -1, scan_b = -1;  // a scan of each group, or -1: the whole groups
  double checked_fitness = 0;    // 0: not checked, or the checked pose failed
  bool operator<(const Candidate& o) const {
    return std::tie(checked_fitness, verified, resemblance, o.a, o.b, o.scan_a, o.scan_b) <
           std::tie(o.checked_fitness, o.verified, o.resemblance, a, b, scan_a, scan_b);
  }
};

/// The matched shingles of `from` and `to` and the rigid motion most of them agree with (the
/// consensus, centres within 2 delta: where a registration of the two starts), and when asked
/// their verified overlap.
struct MatchedMotion {
  OverlapHints hints;
  VerifiedOverlap consensus;
  SurfaceOverlap surface;
};

MatchedMotion matched_motion(const Fingerprint& from, const Fingerprint& to, bool with_surface) {
  MatchedMotion m;
  m.hints = overlap_hints(from, to);
  m.consensus = verify_matches(m.hints, VerifyOptions{});
  if (with_surface) m.surface = verified_surface_overlap(from, to);
  return m;
}

/// One side of a candidate pair: its fingerprint, points and scanners.
struct Side {
  const Fingerprint& fingerprint;
  const Surface& cloud;
  const std::vector<ScannerView>& views;
};

/// Every `stride`-th point of `cloud` and its normal (when it has normals).
Surface thinned(const Surface& cloud, std::size_t stride) {
  Surface out;
  const bool normals = cloud.normals.size() == cloud.vertices.size();
  for (std::size_t i = 0; i < cloud.vertices.size(); i += stride) {
    out.vertices.push_back(cloud.vertices[i]);
    if (normals) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

/// Both ways, the largest share of one group's points (moved by `s_to_t` or its inverse) in
/// front of what one of the other group's scanners saw. A registration of two single scans
/// tests only their own scanners; the other members can still rule the merge out.
double groups_free_space_violation(const Group& source, const Group& target,
                                   const Eigen::Matrix4d& s_to_t, double tolerance) {
  constexpr std::size_t kPointsTested = 20000;
  auto stride = [&](const Surface& c) {
    return std::max<std::size_t>(1, c.vertices.size() / kPointsTested);
  };
  double worst = 0;
  const Surface moved_source = transformed(thinned(source.cloud, stride(source.cloud)), s_to_t);
  for (const ScannerView& v : target.views)
    worst = std::max(worst, free_space_violation(moved_source.vertices, target.cloud, v, tolerance,
                                                 moved_source.normals));
  const Surface moved_target =
      transformed(thinned(target.cloud, stride(target.cloud)), s_to_t.inverse());
  for (const ScannerView& v : source.views)
    worst = std::max(worst, free_space_violation(moved_target.vertices, source.cloud, v, tolerance,
                                                 moved_target.normals));
  return worst;
}

/// Whether a refused registration laid enough of one side on the other, normals agreeing, and
/// failed only on how closely the surfaces meet or on what a scanner saw: the shape fitted
/// there, so that pose, or another one later, is a second guess.
bool remembers_refusal(const PairRegistration& r, const RegistrationOptions& o) {
  return (r.refusal == Refusal::HighRmse || r.refusal == Refusal::FreeSpace) &&
         r.fitness >= o.min_fitness && r.normal_agreement >= o.min_normal_agreement;
}

/// The share of the smaller fingerprint's shingles estimated to lie in the larger's, from their
/// resemblance `r` (at least r): a scan's resemblance with a large group shrinks as the group
/// grows, its containment in it does not.
double smaller_contained(const Fingerprint& a, const Fingerprint& b, double r) {
  const double na = static_cast<double>(a.num_shingles), nb = static_cast<double>(b.num_shingles);
  return std::max(r, na <= nb ? containment_estimate(r, na, nb) : containment_estimate(r, nb, na));
}

}  // namespace

int default_registration_budget(std::size_t scans) {
  return scans < 2 ? 0 : static_cast<int>(3 * (scans - 1) / 2);
}

Fingerprint merge_fingerprints(const Fingerprint& a, const Fingerprint& b,
                               const Eigen::Matrix4d& b_to_a) {
  require_comparable(a, b);
  Fingerprint out = a;
  out.name = a.name + "+" + b.name;
  out.num_shingles = a.num_shingles + b.num_shingles;
  out.area = a.area + b.area;
  const Eigen::Matrix3f r = b_to_a.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = b_to_a.topRightCorner<3, 1>().cast<float>();
  for (std::size_t j = 0; j < out.entries.size(); ++j) {
    const MinHashEntry& y = b.entries[j];
    MinHashEntry& x = out.entries[j];
    if (x.hash == y.hash && x.occurrence == y.occurrence) {
      x.multiplicity = std::max(x.multiplicity, y.multiplicity);
    } else if (y.rank < x.rank) {
      x = y;
      x.centre = r * y.centre + t;
      x.normal = r * y.normal;
    }
  }
  return out;
}

ScanAlignment align_scans(const std::vector<Surface>& scans,
                          const std::vector<Fingerprint>& fingerprints,
                          const AlignmentOptions& options,
                          const std::function<void(const RegistrationAttempt&)>& on_attempt) {
  if (scans.size() < 2) throw std::invalid_argument("alignment needs at least two scans");
  if (fingerprints.size() != scans.size())
    throw std::invalid_argument("one fingerprint per scan is needed");
  const double hint_radius =
      options.hint_radius > 0 ? options.hint_radius : fingerprints[0].params.shingles.rho;

  std::vector<Group> groups;
  for (std::size_t i = 0; i < scans.size(); ++i)
    // Registration needs outward normals: a mesh's from its triangles.
    groups.push_back({{static_cast<int>(i)},
                      {Eigen::Matrix4d::Identity()},
                      as_oriented_cloud(scans[i]),
                      fingerprints[i],
                      true,
                      own_view(scans[i])});
  const std::size_t n = scans.size();
  const int budget =
      options.max_registrations > 0 ? options.max_registrations : default_registration_budget(n);

  std::priority_queue<Candidate> heap;
  std::size_t checks = 0;
  // Scan pairs an earlier registration placed and refused for a misfit (remembers_refusal).
  // No join of two groups holding such a pair across them is accepted, so none is tried: the
  // budget goes to joins that can pass.
  std::set<std::pair<int, int>> refused_pairs;
  auto refused_before = [&](int a, int b) {
    if (!options.remember_refusals) return false;
    for (int s : groups[a].scans)
      for (int t : groups[b].scans)
        if (refused_pairs.count({std::min(s, t), std::max(s, t)})) return true;
    return false;
  };
  auto group_side = [&](int g) {
    return Side{groups[g].fingerprint, groups[g].cloud, groups[g].views};
  };
  // Scores a batch of candidates (their groups, or scans: scan i is group i) in parallel and
  // pushes those resembling enough; the heap's order does not depend on the order of pushes.
  auto push_all = [&](std::vector<Candidate> batch) {
    std::vector<char> kept(batch.size(), 0), checked(batch.size(), 0);
    tbb::parallel_for(std::size_t{0}, batch.size(), [&](std::size_t k) {
      Candidate& c = batch[k];
      if (refused_before(c.a, c.b)) return;
      const Side x = group_side(c.scan_a >= 0 ? c.scan_a : c.a);
      const Side y = group_side(c.scan_b >= 0 ? c.scan_b : c.b);
      const MatchedMotion m =
          matched_motion(x.fingerprint, y.fingerprint, options.rank_by_verified_overlap);
      const double resemblance = m.consensus.resemblance.resemblance;
      if (smaller_contained(x.fingerprint, y.fingerprint, resemblance) < options.min_resemblance)
        return;
      kept[k] = 1;
      c.verified = options.rank_by_verified_overlap ? m.surface.overlap : m.consensus.verified;
      c.resemblance = resemblance;
      if (!options.check_guesses || m.consensus.inliers < kMinMotionInliers) return;
      checked[k] = 1;
      const PairRegistration check =
          check_guess(x.cloud, y.cloud, options.registration, m.consensus.a_to_b, x.views, y.views);
      if (check.accepted) c.checked_fitness = check.fitness;
    });
    for (std::size_t k = 0; k < batch.size(); ++k) {
      if (kept[k]) heap.push(batch[k]);
      checks += checked[k];
    }
  };
  std::vector<Candidate> initial;
  for (int a = 0; a < static_cast<int>(groups.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(groups.size()); ++b) initial.push_back({0, 0, a, b});
  push_all(std::move(initial));

  ScanAlignment out;
  out.confidence.assign(n, 1.0);
  while (!heap.empty() && static_cast<int>(out.attempts.size()) < budget) {
    const Candidate c = heap.top();
    heap.pop();
    if (!groups[c.a].alive || !groups[c.b].alive) continue;  // stale: a group has merged
    if (refused_before(c.a, c.b)) continue;  // a refusal since it was pushed rules it out
    const bool whole = c.scan_a < 0;
    // Whole groups: the one with fewer points moves onto the other. Single scans: a onto b; the
    // first n groups keep each scan's own cloud after merging.
    const bool a_is_source =
        !whole || groups[c.a].cloud.vertices.size() <= groups[c.b].cloud.vertices.size();
    const int source = a_is_source ? c.a : c.b, target = a_is_source ? c.b : c.a;
    const Surface& source_cloud = whole ? groups[source].cloud : groups[c.scan_a].cloud;
    const Surface& target_cloud = whole ? groups[target].cloud : groups[c.scan_b].cloud;
    const Fingerprint& source_fp = whole ? groups[source].fingerprint : fingerprints[c.scan_a];
    const Fingerprint& target_fp = whole ? groups[target].fingerprint : fingerprints[c.scan_b];
    // The candidate's verified overlap is this pair's when it ranked by it (the score does not
    // depend on the order of the two).
    const MatchedMotion matched =
        matched_motion(source_fp, target_fp, !options.rank_by_verified_overlap);
    const OverlapHints& hints = matched.hints;
    const VerifiedOverlap& consensus = matched.consensus;
    RegistrationAttempt attempt;
    attempt.source_scans = groups[source].scans;
    attempt.target_scans = groups[target].scans;
    attempt.source_scan = c.scan_a;
    attempt.target_scan = c.scan_b;
    attempt.resemblance = c.resemblance;
    attempt.consensus = consensus.verified;
    attempt.verified = options.rank_by_verified_overlap ? c.verified : matched.surface.overlap;
    attempt.hints = hints.matches.size();
    std::optional<Eigen::Matrix4d> guess;
    if (options.start_from_verified && consensus.inliers >= kMinMotionInliers)
      guess = consensus.a_to_b;
    attempt.result = register_pair(
        source_cloud, target_cloud,
        points_near(source_cloud.vertices, matched_centres(hints.matches, true), hint_radius),
        points_near(target_cloud.vertices, matched_centres(hints.matches, false), hint_radius),
        options.registration, guess, whole ? groups[source].views : own_view(scans[c.scan_a]),
        whole ? groups[target].views : own_view(scans[c.scan_b]));
    // The source group's frame onto the target group's.
    Eigen::Matrix4d s_to_t = attempt.result.source_to_target;
    if (!whole) {
      auto member = [&](const Group& g, int scan) {
        return g.to_group[std::find(g.scans.begin(), g.scans.end(), scan) - g.scans.begin()];
      };
      s_to_t =
          member(groups[target], c.scan_b) * s_to_t * member(groups[source], c.scan_a).inverse();
      if (attempt.result.accepted &&
          groups[source].scans.size() + groups[target].scans.size() > 2) {
        const RegistrationOptions& r = options.registration;
        attempt.result.free_space_violation =
            std::max(attempt.result.free_space_violation,
                     groups_free_space_violation(groups[source], groups[target], s_to_t,
                                                 r.free_space_tolerance * r.voxel_size));
        if (attempt.result.free_space_violation > r.max_free_space_violation) {
          attempt.result.accepted = false;
          attempt.result.refusal = Refusal::FreeSpace;
        }
      }
    }
    if (options.remember_refusals && remembers_refusal(attempt.result, options.registration))
      for (int s : groups[source].scans)
        for (int t : groups[target].scans) refused_pairs.insert({std::min(s, t), std::max(s, t)});
    attempt.confidence = pose_confidence(attempt.result, options.registration);
    out.attempts.push_back(attempt);
    if (on_attempt) on_attempt(attempt);
    if (!attempt.result.accepted) {
      // Try the groups' single scans against each other, best first.
      if (whole && (groups[c.a].scans.size() > 1 || groups[c.b].scans.size() > 1)) {
        std::vector<Candidate> scan_pairs;
        for (int sa : groups[c.a].scans)
          for (int sb : groups[c.b].scans) scan_pairs.push_back({0, 0, c.a, c.b, sa, sb});
        push_all(std::move(scan_pairs));
      }
      continue;
    }
    for (const int g : {source, target})
      for (int scan : groups[g].scans)
        out.confidence[scan] = std::min(out.confidence[scan], attempt.confidence);
    Group merged;
    merged.scans = groups[target].scans;
    merged.to_group = groups[target].to_group;
    merged.cloud = groups[target].cloud;
    for (std::size_t k = 0; k < groups[source].scans.size(); ++k) {
      merged.scans.push_back(groups[source].scans[k]);
      merged.to_group.push_back(s_to_t * groups[source].to_group[k]);
    }
    merged.views = groups[target].views;
    const std::size_t offset = merged.cloud.vertices.size();
    for (const ScannerView& v : groups[source].views)
      merged.views.push_back(
          {s_to_t.topLeftCorner<3, 3>() * v.position + s_to_t.topRightCorner<3, 1>(),
           v.first + offset, v.last + offset});
    append_points(merged.cloud, transformed(groups[source].cloud, s_to_t));
    merged.fingerprint =
        merge_fingerprints(groups[target].fingerprint, groups[source].fingerprint, s_to_t);
    groups[source].alive = groups[target].alive = false;
    groups.push_back(std::move(merged));
    const int id = static_cast<int>(groups.size()) - 1;
    std::vector<Candidate> with_merged;
    for (int g = 0; g < id; ++g)
      if (groups[g].alive) with_merged.push_back({0, 0, g, id});
    push_all(std::move(with_merged));
  }

  out.to_common.assign(scans.size(), Eigen::Matrix4d::Identity());
  for (const Group& g : groups) {
    if (!g.alive) continue;
    // Re-express the component in the frame of its first scan.
    const auto first = std::min_element(g.scans.begin(), g.scans.end()) - g.scans.begin();
    const Eigen::Matrix4d group_to_first = g.to_group[first].inverse();
    for (std::size_t k = 0; k < g.scans.size(); ++k)
      out.to_common[g.scans[k]] = group_to_first * g.to_group[k];
    std::vector<int> members = g.scans;
    std::sort(members.begin(), members.end());
    if (members.size() == 1) out.confidence[members[0]] = 0.0;
    out.components.push_back(members);
  }
  std::sort(out.components.begin(), out.components.end());
  out.guess_checks = checks;
  std::vector<Surface> clouds;  // the first n groups are the scans themselves
  for (std::size_t i = 0; i < n; ++i) clouds.push_back(std::move(groups[i].cloud));
  RefinedPoses refined =
      refine_poses(clouds, out.to_common, out.components, options.registration, options.refinement);
  out.to_common = std::move(refined.to_common);
  out.refinement_registrations = refined.registrations;
  out.refined_poses = refined.accepted;
  const RegistrationOptions& r = options.registration;
  out.overlaps = aligned_overlaps(scans, out.to_common, out.components, r.voxel_size,
                                  r.icp_distance * r.voxel_size);
  return out;
}

}  // namespace shapeprint
