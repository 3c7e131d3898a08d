// What `db add` and `db query` store or compare for an input: its fingerprint under the store's
// parameters.
#pragma once

#include <string>

#include "shapeprint/io/read_surface.h"
#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

/// The fingerprint of `path` under the store's parameters: a .fp file checked against them and
/// its normalisation (IncompatibleError) and named after the file, or a mesh or scan read,
/// normalised as the store asks, and fingerprinted.
Fingerprint fingerprint_for_store(const std::string& path, const FingerprintStore& store,
                                  const ReadOptions& read = {});

/// A fingerprint made elsewhere (a .fp file) checked against the store: its parameters
/// (FingerprintStore::require_compatible) and, as far as it shows, the store's normalisation: a
/// unit area for `area`; for `diagonal`, shingle centres no farther apart than a unit diagonal
/// allows and not all within a small part of it. Throws IncompatibleError naming the difference.
void require_storable(const Fingerprint& fingerprint, const FingerprintStore& store);

/// The same for a surface already read.
Fingerprint fingerprint_for_store(const Surface& surface, const FingerprintStore& store);

}  // namespace shapeprint
