#include "shapeprint/applications/align_scan_set.h"

#include <algorithm>
#include <set>

#include "shapeprint/util/error.h"

namespace shapeprint {

BatchOptions alignment_batch_defaults() {
  BatchOptions b;
  // Scans overlap in parts, so shingles must be small enough to lie inside the overlap.
  make_alignment_preset(b.request);
  b.auto_scan_preset = false;
  return b;
}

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
