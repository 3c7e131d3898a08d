// A store of an earlier schema version copied into a new store of this one (`db upgrade`), so
// that a collection outlives a change of schema without its source files.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

/// Reads the store of schema version 1 at `old_location` (it is not changed) and creates
/// `new_location` with its parameters, normalisation and LSH banding, keeping `entries` of each
/// fingerprint, with every shape under its name, source and label. `progress(done, total)` after
/// each batch. Returns the shapes copied. StoreError naming a location when the old store is not
/// of version 1 or cannot be read, or a store exists at `new_location`; a new SQLite file is
/// removed again when the copy fails.
std::size_t upgrade_store(
    const std::string& old_location, const std::string& new_location, EntryForm entries,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace shapeprint
