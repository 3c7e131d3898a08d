#include "shapeprint/retrieval/lsh_index.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace shapeprint {

LshIndex::LshIndex(const PackedFingerprints& f, const LshBands& bands)
    : bands_(bands), buckets_(bands.bands), rows_(bands.bands) {
  if (f.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("LSH index holds at most 2^32 fingerprints");
  const std::size_t n = f.size();
  std::vector<std::vector<std::uint64_t>> keys_by_band(bands.bands, std::vector<std::uint64_t>(n));
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t row) {
    const std::vector<std::uint64_t> keys(f.keys(row), f.keys(row) + f.m());
    const std::vector<std::uint64_t> buckets = band_keys(keys, bands);
    for (int b = 0; b < bands.bands; ++b) keys_by_band[b][row] = buckets[b];
  });
  tbb::parallel_for(0, bands.bands, [&](int b) {
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    const std::vector<std::uint64_t>& k = keys_by_band[b];
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t x, std::uint32_t y) { return k[x] != k[y] ? k[x] < k[y] : x < y; });
    buckets_[b].resize(n);
    for (std::size_t i = 0; i < n; ++i) buckets_[b][i] = k[order[i]];
    rows_[b] = std::move(order);
    std::vector<std::uint64_t>().swap(keys_by_band[b]);
  });
}

std::vector<std::size_t> LshIndex::candidates(const std::vector<std::uint64_t>& keys) const {
  const std::vector<std::uint64_t> buckets = band_keys(keys, bands_);
  std::vector<std::size_t> out;
  for (int b = 0; b < bands_.bands; ++b) {
    const auto& sorted = buckets_[b];
    auto [lo, hi] = std::equal_range(sorted.begin(), sorted.end(), buckets[b]);
    for (auto it = lo; it != hi; ++it) out.push_back(rows_[b][it - sorted.begin()]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace shapeprint
