#include "shapeprint/applications/authenticate.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

std::vector<RegionStatus> vertex_status(const Fingerprint& original,
                                        const Fingerprint& suspect_fingerprint,
                                        const Surface& suspect) {
  // Evidence: a winning suspect shingle that agrees with the original's winner is unchanged; one
  // that ranks below the original's winner cannot be in the original (else that one would have
  // lost to it), so it is new. A winner that ranks above says only that the original's is gone.
  std::vector<Eigen::Vector3d> agreeing, changed;
  for (std::size_t j = 0; j < original.entries.size(); ++j) {
    const MinHashEntry &a = original.entries[j], &b = suspect_fingerprint.entries[j];
    const Eigen::Vector3d centre = b.centre.cast<double>();
    if (a.hash == b.hash && a.occurrence == b.occurrence)
      agreeing.push_back(centre);
    else if (b.rank < a.rank)
      changed.push_back(centre);
  }
  const double rho = original.params.shingles.rho;
  const PointGrid agreeing_grid(agreeing, rho), changed_grid(changed, rho);
  auto nearest = [](const PointGrid& grid, const Eigen::Vector3d& p, double radius) {
    double best = INFINITY;
    grid.visit_ball(p, radius, [&](int, double d2) { best = std::min(best, d2); });
    return std::sqrt(best);
  };
  // Each vertex takes the status of the nearest evidence: near the rim of an edit, the shingles
  // that agree still reach over it, and only the new ones inside tell it apart.
  std::vector<RegionStatus> status(suspect.vertices.size(), RegionStatus::Unknown);
  tbb::parallel_for(std::size_t{0}, status.size(), [&](std::size_t v) {
    const double to_agreeing = nearest(agreeing_grid, suspect.vertices[v], rho);
    const double to_changed = nearest(changed_grid, suspect.vertices[v], rho);
    if (to_agreeing <= to_changed && std::isfinite(to_agreeing))
      status[v] = RegionStatus::Unchanged;
    else if (std::isfinite(to_changed))
      status[v] = RegionStatus::Changed;
  });
  return status;
}

Authentication authenticate(const Fingerprint& original, const Surface& suspect) {
  if (!made_for_authentication(original.params))
    throw IncompatibleError("the original's fingerprint '" + original.name +
                            "' was not made for authentication (its spin images are the "
                            "whole-shape ones, which an edit hardly changes): fingerprint the "
                            "original with --fragile");
  if (!original.has_locations)
    throw IncompatibleError("the original's fingerprint '" + original.name +
                            "' keeps keys only: authentication needs its shingle locations");
  Authentication out;
  out.suspect = in_entry_form(fingerprint_surface(suspect, original.params), entry_form(original));
  out.resemblance = estimate_resemblance(original, out.suspect);
  out.vertex_status = vertex_status(original, out.suspect, suspect);
  return out;
}

std::vector<RegionStatus> input_vertex_status(const std::vector<RegionStatus>& vertex_status,
                                              const Surface& suspect) {
  if (suspect.input_index.empty()) return vertex_status;
  std::vector<RegionStatus> out(suspect.input_index.size(), RegionStatus::Unknown);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (suspect.input_index[i] >= 0) out[i] = vertex_status[suspect.input_index[i]];
  return out;
}

RegionShares region_shares(const std::vector<RegionStatus>& vertex_status) {
  std::size_t counts[3] = {0, 0, 0};
  for (RegionStatus s : vertex_status) ++counts[static_cast<int>(s)];
  const double n = static_cast<double>(vertex_status.size());
  if (vertex_status.empty()) return {};
  return {counts[static_cast<int>(RegionStatus::Unchanged)] / n,
          counts[static_cast<int>(RegionStatus::Changed)] / n,
          counts[static_cast<int>(RegionStatus::Unknown)] / n};
}

}  // namespace shapeprint
