// Aligning a set of range scans (what `align` does): checks the inputs, fingerprints them with
// the alignment preset, and runs the fingerprint-guided alignment (alignment/align_scans.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/applications/fingerprint_batch.h"

namespace shapeprint {

/// Fewer points than this make no scan worth registering.
constexpr std::size_t kMinAlignmentPoints = 100;

/// The batch options of alignment: make_alignment_preset (rho 7 %), no automatic scan preset.
BatchOptions alignment_batch_defaults();

struct ScanSetOptions {
  BatchOptions batch = alignment_batch_defaults();  ///< must give one scale
  /// registration.voxel_size <= 0: 1 % of the largest scan's diagonal (default_voxel_size).
  AlignmentOptions alignment;
  /// Refuse two scans of one name (the results are keyed by name, as in alignment.json).
  bool require_unique_names = true;
};

struct ScanSetAlignment {
  ScanAlignment alignment;
  std::vector<Fingerprint> fingerprints;  ///< one per scan
  FingerprintParams params;               ///< that all were made with
  double voxel_size = 0.0;                ///< of the registrations
  /// alignment.components, largest first (stable among equal sizes).
  std::vector<std::vector<int>> components_by_size;
  std::size_t accepted = 0;  ///< registrations that passed
  /// Per component of components_by_size: why it stayed apart from the others ("" when it is
  /// the only one): the refusals of the registrations tried between its scans and the rest, by
  /// reason ("refused: 2 ambiguous, 1 fitness"), or why none was tried.
  std::vector<std::string> apart_reasons;
};

/// `scans` with their `sources` (file paths naming them in errors; empty: their names). Throws
/// std::invalid_argument for fewer than two scans, two with one name (see require_unique_names)
/// or several scales, and InputError for a scan with fewer than kMinAlignmentPoints points.
/// `on_parameters` sees the parameters before fingerprinting; `on_attempt` each registration as it
/// ends.
ScanSetAlignment align_scan_set(
    const std::vector<Surface>& scans, const ScanSetOptions& options, bool show_progress = false,
    const std::vector<std::string>& sources = {},
    const std::function<void(const BatchParameters&)>& on_parameters = {},
    const std::function<void(const RegistrationAttempt&)>& on_attempt = {});

/// How much each two scans overlap, by the best evidence the alignment has: for two scans of one
/// component, the smaller of their shares in the poses found (ScanAlignment::overlaps); for two
/// scans it did not join, the verified overlap of their fingerprints (verified_surface_overlap),
/// an estimate of the same share from their shingle centres. Symmetric, 1 on the diagonal. As a
/// ranking of overlapping scan pairs above disjoint ones it beats either alone (docs/alignment.md).
std::vector<std::vector<double>> overlap_evidence(const ScanSetAlignment& set);

/// One component's scans moved into its common frame as one cloud; `scan_of_point[k]` is the
/// scan point k came from. Normals are kept when every scan has them.
struct ComponentCloud {
  Surface points;
  std::vector<int> scan_of_point;
};
ComponentCloud component_cloud(const std::vector<Surface>& scans, const ScanAlignment& alignment,
                               const std::vector<int>& component);

}  // namespace shapeprint
