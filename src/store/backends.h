// Internal to the store: the two backends and the row encoding they share.
#pragma once

#include <functional>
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

/// The columns of a shape's row that hold its fingerprint, as both backends store them: the
/// compact keys (2 bytes each), the quantised locations (empty in a keys-only store), and a
/// checksum of both and of the counts.
struct EncodedShape {
  std::string keys, locations;
  long long checksum = 0;
  std::vector<std::uint64_t> key_values;  ///< the keys as the index bands them
};
EncodedShape encode_shape(const FingerprintStore& store, const Fingerprint& fingerprint);

/// The stored form (FingerprintStore::stored_form) rebuilt from a row, its checksum checked;
/// StoreError naming `location` and the shape on any defect.
Fingerprint decode_shape(const StoreHeader& header, const ShapeRecord& record, long long distinct,
                         const std::string& keys, const std::string& locations, long long checksum,
                         const std::string& location);

/// The compact keys of a row alone (what a query compares; not checksummed, as before).
std::vector<std::uint64_t> decode_keys(const std::string& keys, int m, const std::string& origin);

/// A store of schema version 1 (docs/database.md), read for `upgrade_store`: its header (the
/// entries field is not set), then its shapes in id order in batches, whole fingerprints decoded
/// and checked. StoreError naming `location` when it is not such a store or a row is corrupt.
using Version1Header = std::function<void(const StoreHeader& header, std::size_t shapes)>;
using Version1Batch = std::function<void(std::vector<StoredShape>&& batch)>;
void read_sqlite_version_1(const std::string& path, const Version1Header& on_header,
                           const Version1Batch& on_batch);
void read_postgres_version_1(const std::string& location, const Version1Header& on_header,
                             const Version1Batch& on_batch);
/// Shapes per batch of those readers.
constexpr std::size_t kVersion1Batch = 500;

/// The header fields both schema versions share, checked and decoded.
StoreHeader decode_header_fields(const std::string& params, const std::string& normalization,
                                 long long bands, long long rows, double threshold,
                                 const std::string& location);
/// A version 1 row's fingerprint: the whole .fp bytes, checked to be a single scale.
Fingerprint decode_version_1_fingerprint(const std::string& blob, const std::string& location,
                                         const std::string& name);

/// The header row's columns checked and decoded; InputError naming `location` on any defect.
StoreHeader decode_header(long long schema_version, const std::string& params,
                          const std::string& normalization, long long bands, long long rows,
                          double threshold, const std::string& entries,
                          const std::string& location);

/// The LSH self-join both backends run (FingerprintStore::lsh_pairs): the primary key (band,
/// bucket, shape) of lsh_buckets serves it.
constexpr const char* kLshSelfJoin =
    "SELECT DISTINCT a.shape, b.shape FROM lsh_buckets a JOIN lsh_buckets b ON a.band = b.band "
    "AND a.bucket = b.bucket AND a.shape < b.shape ORDER BY 1, 2";

/// The bucket keys stored for a fingerprint's compact keys: the low 32 bits of each band's key, as
/// signed integers (4 bytes in either database). Chance collisions only add candidates, which
/// the exact re-ranking drops: about 250 x 2^-32 per stored shape and query.
std::vector<long long> bucket_columns(const std::vector<std::uint64_t>& keys, const LshBands& b);

}  // namespace shapeprint
