#include "shapeprint/store/query_store.h"

namespace shapeprint {

StoreQueryResult query_store(FingerprintStore& store, const std::vector<std::uint64_t>& keys,
                             std::size_t top, double min_resemblance, QueryMethod method) {
  StoreQueryResult out;
  std::vector<std::int64_t> ids;  // empty: every stored shape
  if (method == QueryMethod::Auto)
    method = min_resemblance >= store.header().lsh_threshold ? QueryMethod::Index
                                                             : QueryMethod::Exhaustive;
  out.used_index = method == QueryMethod::Index;
  if (out.used_index) {
    ids = store.lsh_candidates(keys);
    if (ids.empty()) return out;
  }
  const PackedFingerprints compared = store.load_keys(ids);
  out.compared = compared.size();
  out.matches = compared.query(keys, top, min_resemblance);
  return out;
}

}  // namespace shapeprint
