// The fingerprint: a length-m min-hash vector plus the header of every parameter that must agree
// for two fingerprints to be comparable (paper, Section 5: seed, delta, rho, spin-image
// parameters, k, ...).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/minhash.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/hashing/rabin_hash.h"
#include "shapeprint/sampling/sample_surface.h"
#include "shapeprint/shingles/shingle.h"
#include "shapeprint/signatures/signature_code.h"
#include "shapeprint/signatures/spin_image.h"

namespace shapeprint {

/// Version of the pipeline that turns a surface into signatures. Raise it whenever the same input
/// and parameters would give other signatures, so that old and new fingerprints refuse to meet.
/// 1: per-triangle quadrature, kd-tree shingles (format version 2 files). 2: quadrature merged
/// per cell (independent of tessellation), patch-graph shingles, projection onto the measure.
/// 3: spin-image coordinates and shares in single precision, added into four copies of the
/// image (at the default quantisation the signatures of every shared shape stayed the same; at
/// fine quantisation they differ). 4: sampling seeds that survive a re-save at 6 significant
/// digits (anchors by a margin over smoothly weighted local centroids, draws turned towards the
/// nearest anchor; equal hard-core ranks decided by the key order).
constexpr std::uint32_t kAlgorithmVersion = 4;

/// The largest fingerprint length m a .fp file holds.
constexpr int kMaxFingerprintLength = 1'000'000;

/// Every parameter of the pipeline, with lengths absolute (file units): one options struct per
/// stage in the order of the data flow, plus what spans stages (the seed, which sampling, sign
/// projections and permutations all draw from; m; the algorithm version). Fill the lengths with
/// resolve_parameters() before computing.
struct FingerprintParams {
  std::uint64_t seed = 1;
  SamplingOptions sampling;        ///< samples: spacing delta and method
  SurfaceMeasureOptions measure;   ///< quadrature points and patches spin images integrate over
  ShingleOptions shingles;         ///< radius rho and the normal of each shingle
  SpinImageOptions spin;           ///< spin-image bins and quantisation
  SignatureCodeOptions signature;  ///< how a spin image becomes bits
  RabinOptions rabin;              ///< how the bits become a hash
  int m = 1000;                    ///< fingerprint length (number of permutations)
  std::uint32_t algorithm = kAlgorithmVersion;  ///< pipeline version that made the signatures
  bool operator==(const FingerprintParams&) const = default;
};

/// Names and values of the fields where `a` and `b` differ, e.g. "rho 0.01 vs 0.02". Every
/// field counts except flip_normals (complement and ordinary fingerprints are meant to meet).
std::vector<std::string> parameter_differences(const FingerprintParams& a,
                                               const FingerprintParams& b);

nlohmann::json to_json(const FingerprintParams& params);

struct Fingerprint {
  FingerprintParams params;
  std::string name;                   ///< the input's file name without extension
  std::uint64_t num_shingles = 0;     ///< size of the hash multiset
  std::uint64_t num_distinct = 0;     ///< distinct hashes in it
  double area = 0.0;                  ///< surface area in file units squared
  std::vector<MinHashEntry> entries;  ///< params.m entries
  /// Bits kept of each winner: 64 is the whole winner (hash and occurrence); fewer is the compact
  /// form a store keeps, where `hash` holds the low bits of the mixed key and occurrence is 1
  /// (compact_fingerprint.h). Only fingerprints of one width are compared.
  int key_bits = 64;
  /// Whether the entries carry their shingles' centres and normals (a keys-only store's do not).
  bool has_locations = true;
};

/// Throws IncompatibleError naming both fingerprints and the differing parameters (or key widths).
void require_comparable(const Fingerprint& a, const Fingerprint& b);

}  // namespace shapeprint
