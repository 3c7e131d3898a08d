// A store in the layout of schema version 1 (whole .fp files, 64-bit keys and buckets, an index
// by shape), written by raw SQL as a build before 2026-12-24 left it: for the tests of
// `db upgrade` and the baseline of bench/store_size.
#pragma once

#include <string>
#include <vector>

#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint::fixtures {

/// `location`: an SQLite path (no file there yet) or a PostgreSQL URI (an empty database).
/// `shapes` hold whole fingerprints; their ids are 1, 2, ... in order. Throws
/// std::runtime_error when the database refuses.
void write_version_1_store(const std::string& location, const StoreHeader& header,
                           const std::vector<StoredShape>& shapes);

}  // namespace shapeprint::fixtures
