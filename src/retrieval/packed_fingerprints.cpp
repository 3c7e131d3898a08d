#include "shapeprint/retrieval/packed_fingerprints.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace shapeprint {

std::vector<std::uint64_t> min_hash_keys(const Fingerprint& fingerprint) {
  std::vector<std::uint64_t> keys;
  keys.reserve(fingerprint.entries.size());
  for (const MinHashEntry& e : fingerprint.entries)
    keys.push_back(fingerprint.key_bits < 64 ? e.hash : occurrence_key(e.hash, e.occurrence));
  return keys;
}

int matching_keys(const std::uint64_t* a, const std::uint64_t* b, int m) {
  int same = 0;
  for (int j = 0; j < m; ++j) same += a[j] == b[j];
  return same;
}

void rank_matches(std::vector<Match>& matches, std::size_t top, double min_resemblance) {
  std::erase_if(matches, [&](const Match& x) { return x.resemblance < min_resemblance; });
  auto better = [](const Match& x, const Match& y) {
    return x.matches != y.matches ? x.matches > y.matches : x.id < y.id;
  };
  if (matches.size() > top) {
    std::partial_sort(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(top),
                      matches.end(), better);
    matches.resize(top);
  } else {
    std::sort(matches.begin(), matches.end(), better);
  }
}

void PackedFingerprints::reserve(std::size_t rows) {
  ids_.reserve(rows);
  keys_.reserve(rows * m_);
}

void PackedFingerprints::add(std::int64_t id, const std::vector<std::uint64_t>& keys) {
  if (keys.size() != static_cast<std::size_t>(m_))
    throw std::invalid_argument("fingerprint of length " + std::to_string(keys.size()) +
                                " added to a collection of m = " + std::to_string(m_));
  ids_.push_back(id);
  keys_.insert(keys_.end(), keys.begin(), keys.end());
}

void PackedFingerprints::check_query(const std::vector<std::uint64_t>& query) const {
  if (query.size() != static_cast<std::size_t>(m_))
    throw std::invalid_argument("query of length " + std::to_string(query.size()) +
                                " against a collection of m = " + std::to_string(m_));
  if (key_bits_ >= 64) return;
  for (std::uint64_t key : query)
    if (key >> key_bits_)
      throw std::invalid_argument("query keys are wider than the collection's " +
                                  std::to_string(key_bits_) +
                                  "-bit keys (compare a fingerprint in the store's form: "
                                  "FingerprintStore::stored_keys)");
}

std::vector<Match> PackedFingerprints::query(const std::vector<std::uint64_t>& query,
                                             std::size_t top, double min_resemblance) const {
  check_query(query);
  // Each thread keeps its own best `top`, so memory stays O(threads x top) at any size.
  tbb::combinable<std::vector<Match>> best;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, size(), 4096), [&](const auto& range) {
    std::vector<Match>& local = best.local();
    for (std::size_t row = range.begin(); row != range.end(); ++row) {
      const int same = matching_keys(query.data(), keys(row), m_);
      const double r = static_cast<double>(same) / m_;
      if (r >= min_resemblance) local.push_back({ids_[row], same, r});
    }
    if (local.size() > 4 * top + 64) rank_matches(local, top, min_resemblance);
  });
  std::vector<Match> all;
  best.combine_each(
      [&](const std::vector<Match>& v) { all.insert(all.end(), v.begin(), v.end()); });
  rank_matches(all, top, min_resemblance);
  return all;
}

std::vector<Match> PackedFingerprints::rerank(const std::vector<std::uint64_t>& query,
                                              const std::vector<std::size_t>& rows, std::size_t top,
                                              double min_resemblance) const {
  check_query(query);
  std::vector<Match> out;
  out.reserve(rows.size());
  for (std::size_t row : rows) {
    const int same = matching_keys(query.data(), keys(row), m_);
    out.push_back({ids_[row], same, static_cast<double>(same) / m_});
  }
  rank_matches(out, top, min_resemblance);
  return out;
}

std::vector<std::vector<double>> resemblance_matrix(const PackedFingerprints& f) {
  const std::size_t n = f.size();
  std::vector<std::vector<double>> r(n, std::vector<double>(n, 1.0));
  // Each pair once; task i writes row i right of the diagonal and column i below it.
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    for (std::size_t j = i + 1; j < n; ++j)
      r[i][j] = r[j][i] = static_cast<double>(matching_keys(f.keys(i), f.keys(j), f.m())) / f.m();
  });
  return r;
}

}  // namespace shapeprint
