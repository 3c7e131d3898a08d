// Internal to the store: the two backends and the row encoding they share.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "shapeprint/store/fingerprint_store.h"

namespace shapeprint {

std::unique_ptr<FingerprintStore> create_sqlite_store(const std::string& path,
                                                      const StoreHeader& header,
                                                      const StoreOptions& options);
std::unique_ptr<FingerprintStore> open_sqlite_store(const std::string& path,
                                                    const StoreOptions& options);
std::unique_ptr<FingerprintStore> create_postgres_store(const std::string& location,
                                                        const StoreHeader& header,
                                                        const StoreOptions& options);
std::unique_ptr<FingerprintStore> open_postgres_store(const std::string& location,
                                                      const StoreOptions& options);

/// The m keys as 8 little-endian bytes each, and back (InputError naming `origin` on a bad size).
std::string pack_keys(const std::vector<std::uint64_t>& keys);
std::vector<std::uint64_t> unpack_keys(const std::string& bytes, int m, const std::string& origin);

/// The header row's columns checked and decoded; InputError naming `location` on any defect.
StoreHeader decode_header(long long schema_version, const std::string& params,
                          const std::string& normalization, long long bands, long long rows,
                          double threshold, const std::string& location);

/// A stored fingerprint blob (the .fp bytes) decoded and checked to be a single scale.
Fingerprint decode_stored_fingerprint(const std::string& blob, const std::string& location,
                                      const std::string& name);

/// The LSH self-join both backends run (FingerprintStore::lsh_pairs): the primary key (band,
/// bucket, shape) of lsh_buckets serves it.
constexpr const char* kLshSelfJoin =
    "SELECT DISTINCT a.shape, b.shape FROM lsh_buckets a JOIN lsh_buckets b ON a.band = b.band "
    "AND a.bucket = b.bucket AND a.shape < b.shape ORDER BY 1, 2";

/// The bucket keys stored for a fingerprint, as the signed 64-bit integers SQL columns hold.
std::vector<long long> bucket_columns(const std::vector<std::uint64_t>& keys, const LshBands& b);

}  // namespace shapeprint
