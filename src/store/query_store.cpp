#include "shapeprint/store/query_store.h"

#include <stdexcept>

namespace shapeprint {

QueryMethod query_method_from_string(const std::string& name) {
  if (name == "index") return QueryMethod::Index;
  if (name == "exhaustive") return QueryMethod::Exhaustive;
  if (name == "auto") return QueryMethod::Auto;
  throw std::invalid_argument("method must be 'auto', 'index' or 'exhaustive', not '" + name + "'");
}

StoreQueryResult query_store(FingerprintStore& store, const Fingerprint& query, std::size_t top,
                             double min_resemblance, QueryMethod method) {
  store.require_compatible(query);
  const std::vector<std::uint64_t> keys = store.stored_keys(query);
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
