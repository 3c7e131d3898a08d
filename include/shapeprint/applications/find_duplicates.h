// Finding every copy, variant and part in a collection of shapes (what `shapeprint duplicates`
// does): each shape fingerprinted scale-normalised, and at absolute part scales; candidate pairs
// from an LSH self-join (never all pairs), re-ranked exactly, related and grouped.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

/// How two shapes of a collection are related.
enum class Relation {
  Copy,     ///< the same shape moved, re-saved or rescaled: verified >= copy_resemblance
  Variant,  ///< shares much of its geometry: verified >= min_resemblance
  Part,     ///< most of the smaller shape lies on the larger, at the same scale: verified
            ///< containment >= min_containment; or it is so contained in one of the larger's
            ///< separate pieces (DuplicatePair::piece)
};
std::string to_string(Relation relation);

struct DuplicateOptions {
  /// A pair whose verified resemblance, scale-normalised (unit diagonal, whole-shape defaults),
  /// reaches this is a copy or a variant. This and min_containment were chosen on the
  /// development half of bench/duplicates: the highest recall at pairwise precision >= 0.99 over
  /// a grid from 0.05. A grid from 0.01 chose 0.025 there, which on the validation half relates
  /// different models of one class (precision 0.65), so the default stays (docs/duplicates.md).
  double min_resemblance = 0.05;
  double copy_resemblance = 0.8;  ///< at or above: a copy
  /// Otherwise a pair is a part when this share of the smaller shape's part-scale shingles is
  /// estimated to lie in the larger's, from the verified resemblance (verified_containment).
  double min_containment = 0.2;
  /// A pair that reaches min_containment is a part, even when it resembles as much as a variant,
  /// if the smaller shape holds at most this share of the larger's part-scale shingles (about
  /// its share of the area): a model cut to 70 % or saved beside another is part of the larger
  /// file, not a variant of it. On 16 development models of bench/duplicates, re-sampled copies
  /// keep 0.92-1.0 of the shingles and noisy ones 0.72-1.0, cut-70 parts 0.7, merged ones
  /// 0.55-0.9 (docs/duplicates.md).
  double part_size_ratio = 0.85;
  /// A pair whose fingerprints resemble (estimated resemblance >= surface_min_resemblance) but
  /// verify below it (or below min_resemblance) is compared on the surfaces themselves, in the
  /// motion its matched shingles agree on (surface_agreement): it is a variant when that share of
  /// either shape lies on the other. Noisy and re-sampled copies share few shingles, yet the few
  /// that fit one motion give the copy's motion. Needs the shapes (not for a store's fingerprints).
  /// The share was chosen on the development half of bench/duplicates (the highest recall at
  /// pairwise precision >= 0.99 over 0.50-0.99, at the other defaults; docs/duplicates.md).
  bool surface_check = true;
  double surface_min_resemblance = 0.05;
  double min_surface_share = 0.79;
  std::size_t surface_points = 5000;  ///< points sampled on each shape for the comparison
  bool parts = true;  ///< fingerprint at the part scales too (three fingerprints a shape)
  /// Fingerprint each separate piece of a mesh too (connected pieces of at least a tenth of its
  /// area, the 8 largest; separate_pieces), scale-normalised as the whole: a model then meets a
  /// plate or an assembly holding a copy of it.
  bool pieces = true;
  int m = 1000;
  std::uint64_t seed = 1;
  ResourceLimits limits;
  ReadOptions read;
  bool show_progress = false;  ///< bars on stderr over reading, fingerprinting and comparing
};

struct DuplicatePair {
  std::size_t a = 0, b = 0;  ///< indices into Duplicates::paths; a part pair has the part as a
  double resemblance = 0.0;  ///< estimated, scale-normalised
  /// The resemblance times the share of the matched shingle pairs that one motion (rigid, or a
  /// reflection and one) fits: chance matches between unrelated shapes fit none. 0 when the
  /// resemblance is below min_resemblance (not verified) and for a pair found through a piece.
  double verified = 0.0;
  /// Share of a's shingles estimated to lie in b (containment_estimate) at the part scale both
  /// were fingerprinted at where it is largest; unset when they share none (diagonals more than
  /// 2-4x apart) or without parts. For a pair found through a piece: a's share in that piece,
  /// both scale-normalised.
  std::optional<double> containment;
  /// The share of either shape lying on the other in the pair's motion (surface_agreement), when
  /// the surfaces were compared (DuplicateOptions::surface_check).
  std::optional<double> surface_share;
  /// The same from the verified part-scale resemblance; set when containment reaches
  /// min_containment (the pair was tried as a part).
  std::optional<double> verified_containment;
  /// The smaller shape's part-scale shingles over the larger's, at the level of `containment`
  /// (DuplicateOptions::part_size_ratio); unset with it.
  std::optional<double> size_ratio;
  Relation relation = Relation::Variant;
  /// The separate piece of b (1 = the largest) that a is a copy or variant of, when the pair was
  /// found through it (a part); 0 otherwise.
  std::size_t piece = 0;
  /// b is a mirror image of a: a reflection explains the matched shingles clearly better than
  /// any rigid motion (never for mirror-symmetric shapes, whose mirror image is a moved copy).
  bool mirrored = false;
  /// Taking a's file coordinates onto b's (a similarity, improper when mirrored): the motion the
  /// matched shingles agree on, set for every related pair.
  std::optional<Eigen::Matrix4d> transform;
};

struct Duplicates {
  std::vector<std::string> paths;                ///< the inputs that were read, in input order
  std::vector<DuplicatePair> pairs;              ///< by a, then b
  std::vector<std::vector<std::size_t>> groups;  ///< connected by pairs, each sorted; by first
  std::size_t candidate_pairs = 0;               ///< LSH candidates re-ranked exactly
  /// A store's candidates came from the database's own LSH self-join (its index is banded for a
  /// resemblance no higher than min_resemblance); otherwise from a join in memory.
  bool joined_by_store = false;
};

/// The relation the thresholds of `options` give a pair with the scores of `pair` (verified,
/// surface_share, verified_containment, size_ratio), or nullopt when it is unrelated: a copy or
/// variant by the verified resemblance (a variant by the surface share), unless it is a part
/// (verified containment reached) clearly smaller than the other (size_ratio <= part_size_ratio);
/// else a part by the verified containment.
std::optional<Relation> relation_at(const DuplicatePair& pair, const DuplicateOptions& options);

/// Throws std::invalid_argument naming the first .fp file among `paths`: the job fingerprints
/// each shape at its own scales, so it needs the shapes.
void require_shape_paths(const std::vector<std::string>& paths);

/// Reads and fingerprints `paths` (meshes or scans; .fp files are refused: the job fingerprints
/// at its own scales) and finds their related pairs. With `skipped`, unreadable inputs are left
/// out there; without, the first one throws. Throws std::invalid_argument for thresholds out of
/// order (0 < min_resemblance <= copy_resemblance <= 1, 0 < min_containment <= 1,
/// 0 <= part_size_ratio <= 1, 0 < min_surface_share <= 1, surface_points >= 100).
Duplicates find_duplicates(const std::vector<std::string>& paths, const DuplicateOptions& options,
                           SkippedInputs* skipped = nullptr);

/// The same for shapes already read, named `names` (one per surface) in the result.
Duplicates find_duplicates(const std::vector<Surface>& surfaces,
                           const std::vector<std::string>& names, const DuplicateOptions& options,
                           SkippedInputs* skipped = nullptr);

/// The fingerprints of a store joined the same way, named by their stored names (without the
/// surface check: a store keeps no surfaces): copies and variants only (a store holds one scale, so
/// there are no parts; `parts` and the part threshold play no part), with the store's m; transforms
/// only for a store without normalisation, whose stored shingle centres are in file coordinates.
/// When min_resemblance is at least the store's LSH threshold (`db init --threshold`) the database
/// joins its own index (FingerprintStore::lsh_pairs) and only shapes in candidate pairs are loaded;
/// below it, every fingerprint is loaded and joined in memory at min_resemblance.
Duplicates find_duplicates(FingerprintStore& store, const DuplicateOptions& options);

/// {"files", "candidate_pairs", "groups": [{"members": [PATH, ...]}], "pairs": [{"a", "b",
/// "resemblance", "verified", "surface_share" (or null), "containment", "verified_containment" and
/// "size_ratio" (or null), "relation", "piece" (or null), "mirrored", "transform" (4 x 4 rows, or
/// null)}]}: what `duplicates --json` prints and shapeprint.duplicates() returns.
nlohmann::json to_json(const Duplicates& duplicates);

}  // namespace shapeprint
