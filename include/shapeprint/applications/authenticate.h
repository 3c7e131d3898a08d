// Mesh authentication (paper, Section 5, "Mesh Authentication"): given the fragile fingerprint
// of an original mesh and a suspect copy, how much of the copy is unchanged, and where.
#pragma once

#include <cstdint>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

enum class RegionStatus : std::uint8_t {
  Unknown = 0,    ///< in no shingle that won a min-hash of the suspect
  Unchanged = 1,  ///< nearest to a winning shingle whose min-hash agrees with the original's
  Changed = 2,    ///< nearest to a winning shingle that the original cannot contain
};

struct Authentication {
  ResemblanceEstimate resemblance;          ///< original vs suspect, with the original's header
  Fingerprint suspect;                      ///< the suspect's fingerprint
  std::vector<RegionStatus> vertex_status;  ///< one per suspect vertex
};

/// `vertex_status` (one per vertex of `suspect`) in the numbering of the suspect's input
/// (Surface::input_index): Unknown for the vertices cleaning dropped. Clouds keep theirs.
std::vector<RegionStatus> input_vertex_status(const std::vector<RegionStatus>& vertex_status,
                                              const Surface& suspect);

/// The shares of the suspect's vertices in each status (0 for an empty list).
struct RegionShares {
  double unchanged = 0.0, changed = 0.0, unknown = 0.0;
};
RegionShares region_shares(const std::vector<RegionStatus>& vertex_status);

/// The status of each vertex of `suspect`, whose fingerprint `suspect_fingerprint` was made with
/// `original.params`, from the nearest evidence within rho: a winning suspect shingle that agrees
/// with the original's winner (Unchanged), or one that ranks below it, and so cannot be in the
/// original (Changed); Unknown with neither near.
std::vector<RegionStatus> vertex_status(const Fingerprint& original,
                                        const Fingerprint& suspect_fingerprint,
                                        const Surface& suspect);

/// Fingerprints `suspect` with exactly `original.params`, compares, and gives each vertex its
/// status (vertex_status). Throws IncompatibleError for an original not made with the fragile
/// preset (made_for_authentication), InputError for a suspect that gets no samples.
Authentication authenticate(const Fingerprint& original, const Surface& suspect);

}  // namespace shapeprint
