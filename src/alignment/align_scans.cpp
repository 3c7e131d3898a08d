#include "shapeprint/alignment/align_scans.h"

#include <Eigen/LU>
#include <algorithm>
#include <map>
#include <queue>
#include <stdexcept>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/fingerprint/resemblance.h"

namespace shapeprint {
namespace {

struct Group {
  std::vector<int> scans;
  std::vector<Eigen::Matrix4d> to_group;  // per member scan, into the group's frame
  Surface cloud;                          // every member's points in the group's frame
  Fingerprint fingerprint;                // in the group's frame
  bool alive = true;
};

struct Candidate {
  double resemblance;
  int a, b;  // group ids, a < b
  bool operator<(const Candidate& o) const {
    return resemblance != o.resemblance ? resemblance < o.resemblance
                                        : std::make_pair(a, b) > std::make_pair(o.a, o.b);
  }
};

Surface moved(const Surface& s, const Eigen::Matrix4d& m) {
  Surface out;
  out.name = s.name;
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = m.topRightCorner<3, 1>();
  for (const Eigen::Vector3d& v : s.vertices) out.vertices.push_back(r * v + t);
  for (const Eigen::Vector3d& n : s.normals) out.normals.push_back(r * n);
  return out;
}

void append(Surface& into, const Surface& part) {
  into.vertices.insert(into.vertices.end(), part.vertices.begin(), part.vertices.end());
  into.normals.insert(into.normals.end(), part.normals.begin(), part.normals.end());
}

std::vector<Eigen::Vector3d> centres(const std::vector<MatchedShingle>& m, bool of_a) {
  std::vector<Eigen::Vector3d> out;
  for (const MatchedShingle& x : m) out.push_back((of_a ? x.centre_a : x.centre_b).cast<double>());
  return out;
}

}  // namespace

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
      options.hint_radius > 0 ? options.hint_radius : fingerprints[0].params.rho;

  std::vector<Group> groups;
  for (std::size_t i = 0; i < scans.size(); ++i)
    // Registration needs outward normals: a mesh's from its triangles.
    groups.push_back({{static_cast<int>(i)},
                      {Eigen::Matrix4d::Identity()},
                      as_oriented_cloud(scans[i]),
                      fingerprints[i],
                      true});
  std::priority_queue<Candidate> heap;
  auto push = [&](int a, int b) {
    const double r = estimate_resemblance(groups[a].fingerprint, groups[b].fingerprint).resemblance;
    if (r >= options.min_resemblance) heap.push({r, std::min(a, b), std::max(a, b)});
  };
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b)
      push(static_cast<int>(a), static_cast<int>(b));

  ScanAlignment out;
  while (!heap.empty()) {
    const Candidate c = heap.top();
    heap.pop();
    if (!groups[c.a].alive || !groups[c.b].alive) continue;  // stale: a group has merged
    // The group with fewer points moves onto the other.
    const bool a_is_source = groups[c.a].cloud.vertices.size() <= groups[c.b].cloud.vertices.size();
    const int source = a_is_source ? c.a : c.b, target = a_is_source ? c.b : c.a;
    const OverlapHints hints =
        overlap_hints(groups[source].fingerprint, groups[target].fingerprint);
    RegistrationAttempt attempt;
    attempt.source_scans = groups[source].scans;
    attempt.target_scans = groups[target].scans;
    attempt.resemblance = c.resemblance;
    attempt.hints = hints.matches.size();
    attempt.result = register_pair(
        groups[source].cloud, groups[target].cloud,
        points_near(groups[source].cloud.vertices, centres(hints.matches, true), hint_radius),
        points_near(groups[target].cloud.vertices, centres(hints.matches, false), hint_radius),
        options.registration);
    out.attempts.push_back(attempt);
    if (on_attempt) on_attempt(attempt);
    if (!attempt.result.accepted) continue;

    const Eigen::Matrix4d& s_to_t = attempt.result.source_to_target;
    Group merged;
    merged.scans = groups[target].scans;
    merged.to_group = groups[target].to_group;
    merged.cloud = groups[target].cloud;
    for (std::size_t k = 0; k < groups[source].scans.size(); ++k) {
      merged.scans.push_back(groups[source].scans[k]);
      merged.to_group.push_back(s_to_t * groups[source].to_group[k]);
    }
    append(merged.cloud, moved(groups[source].cloud, s_to_t));
    merged.fingerprint =
        merge_fingerprints(groups[target].fingerprint, groups[source].fingerprint, s_to_t);
    groups[source].alive = groups[target].alive = false;
    groups.push_back(std::move(merged));
    const int id = static_cast<int>(groups.size()) - 1;
    for (int g = 0; g < id; ++g)
      if (groups[g].alive) push(g, id);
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
    out.components.push_back(members);
  }
  std::sort(out.components.begin(), out.components.end());
  return out;
}

}  // namespace shapeprint
