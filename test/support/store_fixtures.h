// Small stores and synthetic fingerprints for the store tests (test_store, test_store_faults).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "shapeprint/store/fingerprint_store.h"
#include "test_support.h"

namespace shapeprint::fixtures {

/// Parameters of a small store (m = 200), for synthetic fingerprints.
inline FingerprintParams small_params() {
  FingerprintParams p;
  p.sampling.delta = 0.01;
  p.shingles.rho = 0.25;
  p.measure.spacing = 0.01;
  p.measure.patch_size = 0.0625;
  p.shingles.normal_radius = 0.0625;
  p.m = 200;
  return p;
}

inline StoreHeader small_header() {
  StoreHeader h;
  h.params = small_params();
  h.normalization = Normalization::Diagonal;
  h.lsh = choose_lsh_bands(h.params.m, h.lsh_threshold);
  return h;
}

/// A fingerprint whose components each equal `base`'s with probability `shared` (else random).
inline Fingerprint synthetic(const std::string& name, std::uint64_t seed,
                             const Fingerprint* base = nullptr, double shared = 0.0,
                             const FingerprintParams& p = small_params()) {
  std::mt19937_64 rng(seed);
  const std::vector<std::uint64_t> base_keys =
      base ? min_hash_keys(*base) : std::vector<std::uint64_t>();
  return synthetic_fingerprint(p, name,
                               synthetic_keys(rng, p.m, base ? &base_keys : nullptr, shared));
}

inline StoredShape stored(Fingerprint fp, const std::string& label = "") {
  StoredShape s;
  s.record.name = fp.name;
  s.record.source = "/data/" + fp.name + ".off";
  s.record.label = label;
  s.fingerprint = std::move(fp);
  return s;
}

inline std::vector<std::string> names(FingerprintStore& store) {
  std::vector<std::string> out;
  for (const ShapeRecord& r : store.list()) out.push_back(r.name);
  return out;
}

}  // namespace shapeprint::fixtures
