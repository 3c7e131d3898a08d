#include "shapeprint/retrieval/lsh_self_join.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace shapeprint {

std::vector<RowPair> lsh_candidate_pairs(const PackedFingerprints& f, const LshBands& bands) {
  if (f.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("the LSH self-join holds at most 2^32 fingerprints");
  if (bands.bands < 1 || bands.rows < 1 || bands.bands * bands.rows > f.m())
    throw std::invalid_argument("the banding needs b * r <= m and b, r >= 1");
  const std::size_t n = f.size();
  // Row-major bucket keys: row i's b keys at i * b.
  std::vector<std::uint64_t> keys(n * bands.bands);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t row) {
    const std::vector<std::uint64_t> row_keys(f.keys(row), f.keys(row) + f.m());
    const std::vector<std::uint64_t> buckets = band_keys(row_keys, bands);
    std::copy(buckets.begin(), buckets.end(), keys.begin() + row * bands.bands);
  });
  std::vector<std::vector<RowPair>> per_band(bands.bands);
  tbb::parallel_for(0, bands.bands, [&](int b) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted(n);
    for (std::size_t i = 0; i < n; ++i)
      sorted[i] = {keys[i * bands.bands + b], static_cast<std::uint32_t>(i)};
    std::sort(sorted.begin(), sorted.end());
    std::vector<RowPair>& out = per_band[b];
    for (std::size_t lo = 0; lo < n;) {
      std::size_t hi = lo + 1;
      while (hi < n && sorted[hi].first == sorted[lo].first) ++hi;
      for (std::size_t i = lo; i < hi; ++i)
        for (std::size_t j = i + 1; j < hi; ++j)
          out.emplace_back(sorted[i].second, sorted[j].second);
      lo = hi;
    }
    std::sort(out.begin(), out.end());
  });
  std::vector<RowPair> pairs;
  for (const auto& band : per_band) pairs.insert(pairs.end(), band.begin(), band.end());
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace shapeprint
