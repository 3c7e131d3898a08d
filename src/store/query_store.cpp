#include "shapeprint/store/query_store.h"

#include <numeric>

namespace shapeprint {

StoreQueryResult query_store(FingerprintStore& store, const std::vector<std::uint64_t>& keys,
                             std::size_t top, double min_resemblance, QueryMethod method) {
  StoreQueryResult out;
  if (method == QueryMethod::Exhaustive) {
    const PackedFingerprints all = store.load_keys();
    out.compared = all.size();
    out.matches = all.query(keys, top, min_resemblance);
    return out;
  }
  const std::vector<std::int64_t> ids = store.lsh_candidates(keys);
  out.compared = ids.size();
  PackedFingerprints candidates(store.header().params.m);
  for (const StoredShape& s : store.load(ids))
    candidates.add(s.record.id, min_hash_keys(s.fingerprint));
  std::vector<std::size_t> rows(candidates.size());
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  out.matches = candidates.rerank(keys, rows, top, min_resemblance);
  return out;
}

}  // namespace shapeprint
