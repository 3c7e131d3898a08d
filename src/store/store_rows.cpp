#include <bit>

#include "backends.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/util/checksum.h"
#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

long long row_checksum(const std::string& keys, const std::string& locations,
                       std::uint64_t shingles, long long distinct, double area) {
  std::string counts(24, '\0');
  const std::uint64_t values[3] = {shingles, static_cast<std::uint64_t>(distinct),
                                   std::bit_cast<std::uint64_t>(area)};
  for (int v = 0; v < 3; ++v)
    for (int k = 0; k < 8; ++k)
      counts[8 * v + k] = static_cast<char>((values[v] >> (8 * k)) & 0xff);
  std::uint64_t h = fnv1a64(keys, keys.size());
  h = fnv1a64(locations, locations.size(), h);
  return std::bit_cast<long long>(fnv1a64(counts, counts.size(), h));
}

}  // namespace

EncodedShape encode_shape(const FingerprintStore& store, const Fingerprint& fingerprint) {
  const Fingerprint stored = store.stored_form(fingerprint);
  EncodedShape out;
  out.keys = encode_compact_keys(stored);
  out.key_values = min_hash_keys(stored);
  if (stored.has_locations) out.locations = encode_locations(stored.entries);
  out.checksum = row_checksum(out.keys, out.locations, stored.num_shingles,
                              static_cast<long long>(stored.num_distinct), stored.area);
  return out;
}

Fingerprint decode_shape(const StoreHeader& header, const ShapeRecord& record, long long distinct,
                         const std::string& keys, const std::string& locations, long long checksum,
                         const std::string& location) {
  const std::string origin = location + ": shape '" + record.name + "'";
  if (row_checksum(keys, locations, record.shingles, distinct, record.area) != checksum)
    throw StoreError(origin, "stored fingerprint fails its checksum (the database is corrupt)");
  Fingerprint f;
  f.params = header.params;
  f.name = record.name;
  f.num_shingles = record.shingles;
  f.num_distinct = static_cast<std::uint64_t>(distinct);
  f.area = record.area;
  f.entries.resize(header.params.m);
  decode_compact_keys(keys, f, origin);
  f.has_locations = header.entries == EntryForm::Compact;
  if (f.has_locations) decode_locations(locations, f.entries, origin);
  return f;
}

std::vector<std::uint64_t> decode_keys(const std::string& keys, int m, const std::string& origin) {
  if (keys.size() != 2 * static_cast<std::size_t>(m))
    throw StoreError(origin, "stored min-hash keys have " + std::to_string(keys.size()) +
                                 " bytes, expected " + std::to_string(2 * m) +
                                 " (database is corrupt)");
  std::vector<std::uint64_t> out(m);
  for (int j = 0; j < m; ++j)
    out[j] = static_cast<std::uint8_t>(keys[2 * j]) |
             static_cast<std::uint64_t>(static_cast<std::uint8_t>(keys[2 * j + 1])) << 8;
  return out;
}

StoreHeader decode_header_fields(const std::string& params, const std::string& normalization,
                                 long long bands, long long rows, double threshold,
                                 const std::string& location) {
  StoreHeader h;
  h.params = decode_parameters(params, location);
  try {
    h.normalization = normalization_from_string(normalization);
  } catch (const std::invalid_argument& e) {
    throw StoreError(location, std::string("database header: ") + e.what());
  }
  h.lsh = {static_cast<int>(bands), static_cast<int>(rows)};
  h.lsh_threshold = threshold;
  if (bands < 1 || rows < 1 || bands * rows > h.params.m || !(threshold > 0 && threshold < 1))
    throw StoreError(location, "database header holds an invalid LSH banding (corrupt)");
  return h;
}

StoreHeader decode_header(long long schema_version, const std::string& params,
                          const std::string& normalization, long long bands, long long rows,
                          double threshold, const std::string& entries,
                          const std::string& location) {
  if (schema_version == 1)
    throw StoreError(location,
                     "database schema version 1 is not read by this build (it reads version " +
                         std::to_string(kStoreSchemaVersion) +
                         ", with compact entries): copy it into a new store with shapeprint db "
                         "upgrade; this one was not changed");
  if (schema_version != kStoreSchemaVersion)
    throw StoreError(location, "database schema version " + std::to_string(schema_version) +
                                   " is not supported (this build reads version " +
                                   std::to_string(kStoreSchemaVersion) + ")");
  StoreHeader h = decode_header_fields(params, normalization, bands, rows, threshold, location);
  h.schema_version = static_cast<int>(schema_version);
  try {
    h.entries = entry_form_from_string(entries);
  } catch (const std::invalid_argument& e) {
    throw StoreError(location, std::string("database header: ") + e.what());
  }
  if (h.entries == EntryForm::Whole)
    throw StoreError(location, "database header: a store cannot hold whole entries (corrupt)");
  return h;
}

Fingerprint decode_version_1_fingerprint(const std::string& blob, const std::string& location,
                                         const std::string& name) {
  const std::string origin = location + ": shape '" + name + "'";
  std::vector<Fingerprint> scales = decode_fingerprint(blob, origin);
  if (scales.size() != 1) throw StoreError(origin, "stored fingerprint has several scales");
  return std::move(scales[0]);
}

std::vector<long long> bucket_columns(const std::vector<std::uint64_t>& keys, const LshBands& b) {
  std::vector<long long> out;
  for (std::uint64_t k : band_keys(keys, b))
    out.push_back(std::bit_cast<std::int32_t>(static_cast<std::uint32_t>(k)));
  return out;
}

}  // namespace shapeprint
