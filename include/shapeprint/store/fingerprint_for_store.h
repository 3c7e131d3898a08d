// What `db add` and `db query` store or compare for an input: its fingerprint under the store's
// parameters.
#pragma once

#include <string>

#include "shapeprint/io/read_surface.h"
#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

/// The fingerprint of `path` under the store's parameters: a .fp file checked against them
/// (IncompatibleError), or a mesh or scan read, normalised as the store asks, and fingerprinted.
Fingerprint fingerprint_for_store(const std::string& path, const FingerprintStore& store,
                                  const ReadOptions& read = {});

/// The same for a surface already read.
Fingerprint fingerprint_for_store(const Surface& surface, const FingerprintStore& store);

}  // namespace shapeprint
