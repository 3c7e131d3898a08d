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
  Unchanged = 1,  ///< in a winning shingle whose min-hash agrees with the original's
  Changed = 2,    ///< only in winning shingles whose min-hashes disagree
};

struct Authentication {
  ResemblanceEstimate resemblance;          ///< original vs suspect, with the original's header
  Fingerprint suspect;                      ///< the suspect's fingerprint
  std::vector<RegionStatus> vertex_status;  ///< one per suspect vertex
};

/// The shares of the suspect's vertices in each status (0 for an empty list).
struct RegionShares {
  double unchanged = 0.0, changed = 0.0, unknown = 0.0;
};
RegionShares region_shares(const std::vector<RegionStatus>& vertex_status);

/// Fingerprints `suspect` with exactly `original.params` and compares. A vertex is Unchanged when
/// it lies within rho of the centre of a winning suspect shingle whose min-hash agrees (the
/// union of the matching shingles, approximated by their balls); Changed when it lies only in
/// disagreeing ones. Throws InputError for a suspect that gets no samples.
Authentication authenticate(const Fingerprint& original, const Surface& suspect);

}  // namespace shapeprint
