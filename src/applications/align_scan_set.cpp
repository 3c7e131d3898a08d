#include "shapeprint/applications/align_scan_set.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <set>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

BatchOptions alignment_batch_defaults() {
  BatchOptions b;
  // Scans overlap in parts, so shingles must be small enough to lie inside the overlap.
  make_alignment_preset(b.request);
  b.auto_scan_preset = false;
  return b;
}

namespace {

std::string apart_reason(const ScanAlignment& a, const std::vector<int>& component, int budget) {
  auto inside = [&](const std::vector<int>& scans) {
    return std::all_of(scans.begin(), scans.end(), [&](int s) {
      return std::find(component.begin(), component.end(), s) != component.end();
    });
  };
  std::map<std::string, int> refusals;
  for (const RegistrationAttempt& t : a.attempts)
    if (inside(t.source_scans) != inside(t.target_scans) && !t.result.accepted)
      ++refusals[to_string(t.result.refusal)];
  if (refusals.empty())
    return static_cast<int>(a.attempts.size()) >= budget
               ? "no registration with the others was tried before the budget of " +
                     std::to_string(budget) + " ran out"
               : "no registration with the others was tried: their fingerprints resemble too "
                 "little (--min-resemblance)";
  std::string out = "refused:";
  for (const auto& [reason, count] : refusals)
    out += (out.size() > 8 ? ", " : " ") + std::to_string(count) + " " + reason;
  return out;
}

}  // namespace

ScanSetAlignment align_scan_set(const std::vector<Surface>& scans, const ScanSetOptions& options,
                                bool show_progress, const std::vector<std::string>& sources,
                                const std::function<void(const BatchParameters&)>& on_parameters,
                                const std::function<void(const RegistrationAttempt&)>& on_attempt) {
  if (scans.size() < 2) throw std::invalid_argument("align needs at least two scans");
  std::set<std::string> names;
  for (const Surface& s : scans)
    if (options.require_unique_names && !names.insert(s.name).second)
      throw std::invalid_argument("two scans have the same file name; names must be unique");
  for (std::size_t i = 0; i < scans.size(); ++i)
    if (scans[i].vertices.size() < kMinAlignmentPoints)
      throw InputError(i < sources.size() ? sources[i] : scans[i].name,
                       "has " + std::to_string(scans[i].vertices.size()) +
                           " points; alignment needs at least " +
                           std::to_string(kMinAlignmentPoints));
  const BatchParameters parameters = resolve_batch(scans, options.batch);
  if (parameters.scales.size() != 1)
    throw std::invalid_argument("align uses one scale: give one --rho");
  if (on_parameters) on_parameters(parameters);
  ScanSetAlignment out;
  out.params = parameters.scales[0];
  for (auto& made :
       fingerprint_surfaces(scans, parameters.scales, options.batch.limits, show_progress))
    out.fingerprints.push_back(std::move(made[0]));
  AlignmentOptions alignment = options.alignment;
  if (!(alignment.registration.voxel_size > 0))
    alignment.registration.voxel_size = default_voxel_size(scans);
  out.voxel_size = alignment.registration.voxel_size;
  out.alignment = align_scans(scans, out.fingerprints, alignment, on_attempt);
  out.components_by_size = out.alignment.components;
  std::stable_sort(out.components_by_size.begin(), out.components_by_size.end(),
                   [](const auto& x, const auto& y) { return x.size() > y.size(); });
  out.accepted = static_cast<std::size_t>(
      std::count_if(out.alignment.attempts.begin(), out.alignment.attempts.end(),
                    [](const RegistrationAttempt& t) { return t.result.accepted; }));
  const int budget = alignment.max_registrations > 0 ? alignment.max_registrations
                                                     : default_registration_budget(scans.size());
  for (const auto& component : out.components_by_size)
    out.apart_reasons.push_back(out.components_by_size.size() == 1
                                    ? std::string()
                                    : apart_reason(out.alignment, component, budget));
  return out;
}

std::vector<std::vector<double>> overlap_evidence(const ScanSetAlignment& set) {
  const ScanAlignment& a = set.alignment;
  const std::size_t n = set.fingerprints.size();
  std::vector<int> component_of(n, -1);
  for (std::size_t c = 0; c < a.components.size(); ++c)
    for (int i : a.components[c]) component_of[i] = static_cast<int>(c);
  std::vector<std::vector<double>> out(n, std::vector<double>(n, 1.0));
  std::vector<std::pair<std::size_t, std::size_t>> apart;  // scored by their fingerprints
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (component_of[i] == component_of[j])
        out[i][j] = out[j][i] = std::min(a.overlaps[i][j], a.overlaps[j][i]);
      else
        apart.push_back({i, j});
    }
  tbb::parallel_for(std::size_t{0}, apart.size(), [&](std::size_t k) {
    const auto [i, j] = apart[k];
    out[i][j] = out[j][i] =
        verified_surface_overlap(set.fingerprints[i], set.fingerprints[j]).overlap;
  });
  return out;
}

ComponentCloud component_cloud(const std::vector<Surface>& scans, const ScanAlignment& alignment,
                               const std::vector<int>& component) {
  ComponentCloud out;
  for (int i : component) {
    const Surface moved = transformed(scans[i], alignment.to_common[i]);
    append_points(out.points, moved);
    out.scan_of_point.insert(out.scan_of_point.end(), moved.vertices.size(), i);
  }
  if (out.points.normals.size() != out.points.vertices.size()) out.points.normals.clear();
  return out;
}

}  // namespace shapeprint
