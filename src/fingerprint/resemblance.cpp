#include "shapeprint/fingerprint/resemblance.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "shapeprint/util/error.h"

namespace shapeprint {

ResemblanceEstimate estimate_resemblance(const Fingerprint& a, const Fingerprint& b) {
  require_comparable(a, b);
  ResemblanceEstimate est;
  est.m = static_cast<int>(a.entries.size());
  // Every ranked element has multiplicity one, so min(m1j, m2j) = D_j = 1 for a match and
  // D_j = 1 otherwise: the paper's ratio becomes matches / m.
  for (std::size_t j = 0; j < a.entries.size(); ++j) {
    const MinHashEntry& x = a.entries[j];
    const MinHashEntry& y = b.entries[j];
    if (x.hash == y.hash && x.occurrence == y.occurrence) ++est.matches;
  }
  est.resemblance = est.m > 0 ? static_cast<double>(est.matches) / est.m : 0.0;
  return est;
}

MultiScaleEstimate estimate_resemblance(const std::vector<Fingerprint>& a,
                                        const std::vector<Fingerprint>& b) {
  if (a.size() != b.size() || a.empty())
    throw IncompatibleError("fingerprints '" + (a.empty() ? "" : a[0].name) + "' and '" +
                            (b.empty() ? "" : b[0].name) + "' have " + std::to_string(a.size()) +
                            " and " + std::to_string(b.size()) + " scales");
  MultiScaleEstimate out;
  for (std::size_t s = 0; s < a.size(); ++s) {
    out.scales.push_back(estimate_resemblance(a[s], b[s]));
    out.matches += out.scales.back().matches;
    out.m += out.scales.back().m;
  }
  out.combined = out.m > 0 ? static_cast<double>(out.matches) / out.m : 0.0;
  return out;
}

double exact_resemblance(const std::vector<Signature>& a, const std::vector<Signature>& b) {
  auto count = [](const std::vector<Signature>& s) {
    std::unordered_map<std::string, std::uint64_t> counts;
    for (const auto& sig : s) ++counts[std::string(sig.begin(), sig.end())];
    return counts;
  };
  const auto ca = count(a), cb = count(b);
  std::uint64_t inter = 0, uni = 0;
  for (const auto& [sig, n] : ca) {
    auto it = cb.find(sig);
    const std::uint64_t other = it == cb.end() ? 0 : it->second;
    inter += std::min(n, other);
    uni += std::max(n, other);
  }
  for (const auto& [sig, n] : cb)
    if (!ca.count(sig)) uni += n;
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

double containment_estimate(double resemblance, double size_a, double size_b) {
  if (!(size_a > 0)) return 0.0;
  return std::min(1.0, resemblance * (size_a + size_b) / ((1 + resemblance) * size_a));
}

double chernoff_permutations(double r, double relative_error, double eta) {
  return 4.0 * std::log(2.0 / eta) / (relative_error * relative_error * r);
}

}  // namespace shapeprint
