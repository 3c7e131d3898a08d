#include "shapeprint/applications/compare_matrix.h"

#include <tbb/parallel_for.h>

#include <stdexcept>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/retrieval/packed_fingerprints.h"

namespace shapeprint {
namespace {

std::vector<std::vector<double>> verified_matrix(const std::vector<std::vector<Fingerprint>>& fps) {
  const std::size_t n = fps.size();
  std::vector<std::vector<double>> v(n, std::vector<double>(n, 1.0));
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    for (std::size_t j = i + 1; j < n; ++j)
      v[i][j] = verified_surface_overlap(fps[i][0], fps[j][0]).overlap;
  });
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) v[i][j] = v[j][i];
  return v;
}

/// All scales' keys side by side: matches over all of them / (scales x m) is the combined
/// multi-scale estimate.
std::vector<std::vector<double>> combined_resemblance(
    const std::vector<std::vector<Fingerprint>>& fps) {
  PackedFingerprints packed(fps.empty() ? 0 : static_cast<int>(fps[0].size()) * fps[0][0].params.m);
  for (std::size_t i = 0; i < fps.size(); ++i) {
    std::vector<std::uint64_t> keys;
    for (const Fingerprint& scale : fps[i]) {
      const std::vector<std::uint64_t> k = min_hash_keys(scale);
      keys.insert(keys.end(), k.begin(), k.end());
    }
    packed.add(static_cast<std::int64_t>(i), keys);
  }
  return resemblance_matrix(packed);
}

}  // namespace

bool needs_shapes(MatrixScore score) {
  return score == MatrixScore::Registered || score == MatrixScore::Evidence;
}

MatrixScore matrix_score_from_string(const std::string& name) {
  for (MatrixScore s : {MatrixScore::Resemblance, MatrixScore::Verified, MatrixScore::Registered,
                        MatrixScore::Evidence})
    if (name == to_string(s)) return s;
  throw std::invalid_argument(
      "score must be 'resemblance', 'verified', 'registered' or 'evidence', not '" + name + "'");
}

const char* to_string(MatrixScore score) {
  switch (score) {
    case MatrixScore::Resemblance:
      return "resemblance";
    case MatrixScore::Verified:
      return "verified";
    case MatrixScore::Registered:
      return "registered";
    case MatrixScore::Evidence:
      return "evidence";
  }
  return "";
}

std::vector<std::vector<double>> compare_matrix(
    const std::vector<std::vector<Fingerprint>>& fingerprints, MatrixScore score) {
  // Comparable with the first means comparable with each other; estimate_resemblance throws
  // IncompatibleError naming the pair and the differing parameters.
  for (std::size_t i = 1; i < fingerprints.size(); ++i)
    estimate_resemblance(fingerprints[0], fingerprints[i]);
  if (needs_shapes(score))
    throw std::invalid_argument(std::string("the ") + to_string(score) +
                                " score needs the shapes, not only their fingerprints");
  if (score == MatrixScore::Verified) {
    if (!fingerprints.empty() && fingerprints.front().size() != 1)
      throw std::invalid_argument("--score verified needs single-scale fingerprints: one --rho");
    return verified_matrix(fingerprints);
  }
  return combined_resemblance(fingerprints);
}

ExactComparison compare_exactly(const Surface& a, const Surface& b,
                                const std::vector<FingerprintParams>& scales,
                                const ResourceLimits& limits) {
  ExactComparison out;
  double sum = 0;
  for (const FingerprintParams& params : scales) {
    const ShapeSignatures sa = compute_signatures(a, params, nullptr, {}, limits);
    const ShapeSignatures sb = compute_signatures(b, params, nullptr, {}, limits);
    const double r = exact_resemblance(sa.signatures, sb.signatures);
    out.per_scale.push_back(r);
    sum += r;
    out.shingles_a = sa.signatures.size(), out.shingles_b = sb.signatures.size();
  }
  out.resemblance = sum / static_cast<double>(scales.size());
  return out;
}

}  // namespace shapeprint
