// Querying a store: the shapes whose fingerprints most resemble a query's min-hash keys, by the
// store's LSH index (candidates re-ranked exactly) or by an exhaustive pass over every one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

/// Auto: the index when the query asks for no less than the store's LSH threshold (which the
/// index finds with high probability), else the exhaustive pass, which alone is sure below it.
enum class QueryMethod { Index, Exhaustive, Auto };

/// "index", "exhaustive" or "auto"; std::invalid_argument for another name.
QueryMethod query_method_from_string(const std::string& name);

struct StoreQueryResult {
  std::vector<Match> matches;  ///< best first (ids are the store's shape ids)
  std::size_t compared = 0;    ///< fingerprints compared: LSH candidates, or all stored
  bool used_index = false;
};

/// At most `top` shapes with estimated resemblance >= `min_resemblance` to `query`, compared in
/// the store's form (FingerprintStore::stored_keys); IncompatibleError for other parameters. Both
/// methods give the same estimate for a shape; the index may miss shapes (mostly below its
/// threshold).
StoreQueryResult query_store(FingerprintStore& store, const Fingerprint& query, std::size_t top,
                             double min_resemblance, QueryMethod method);

}  // namespace shapeprint
