#include "shapeprint/alignment/overlap_hints.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "shapeprint/util/error.h"

namespace shapeprint {

OverlapHints overlap_hints(const Fingerprint& a, const Fingerprint& b) {
  for (const Fingerprint* f : {&a, &b})
    if (!f->has_locations)
      throw IncompatibleError("fingerprint '" + f->name +
                              "' holds no shingle locations (it comes from a keys-only store)");
  OverlapHints out;
  out.resemblance = estimate_resemblance(a, b);
  out.sample_spacing = a.params.sampling.delta;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> seen;  // pair -> match index
  for (std::size_t j = 0; j < a.entries.size(); ++j) {
    const MinHashEntry& x = a.entries[j];
    const MinHashEntry& y = b.entries[j];
    if (x.hash != y.hash || x.occurrence != y.occurrence) continue;
    const auto [it, added] = seen.insert({{x.shingle, y.shingle}, out.matches.size()});
    if (!added) {
      ++out.matches[it->second].components;
      continue;
    }
    out.matches.push_back({x.shingle, y.shingle, x.centre, y.centre, x.normal, y.normal, 1});
  }
  return out;
}

std::vector<MatchedShingle> consistent_matches(const std::vector<MatchedShingle>& m,
                                               double tolerance) {
  const std::size_t n = m.size();
  auto fits = [&](std::size_t i, std::size_t j) {
    return std::abs((m[i].centre_a - m[j].centre_a).norm() -
                    (m[i].centre_b - m[j].centre_b).norm()) <= tolerance;
  };
  std::vector<std::size_t> support(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (fits(i, j)) ++support[i], ++support[j];
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return support[x] > support[y]; });
  std::vector<std::size_t> kept;
  for (std::size_t i : order)
    if (std::all_of(kept.begin(), kept.end(), [&](std::size_t k) { return fits(i, k); }))
      kept.push_back(i);
  std::sort(kept.begin(), kept.end());
  std::vector<MatchedShingle> out;
  for (std::size_t i : kept) out.push_back(m[i]);
  return out;
}

std::vector<Eigen::Vector3d> matched_centres(const std::vector<MatchedShingle>& matches,
                                             bool side_a) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(matches.size());
  for (const MatchedShingle& m : matches)
    out.push_back((side_a ? m.centre_a : m.centre_b).cast<double>());
  return out;
}

}  // namespace shapeprint
