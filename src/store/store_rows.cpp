#include <bit>

#include "backends.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

std::string pack_keys(const std::vector<std::uint64_t>& keys) {
  std::string out(keys.size() * 8, '\0');
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (int k = 0; k < 8; ++k) out[i * 8 + k] = static_cast<char>((keys[i] >> (8 * k)) & 0xff);
  return out;
}

std::vector<std::uint64_t> unpack_keys(const std::string& bytes, int m, const std::string& origin) {
  if (bytes.size() != static_cast<std::size_t>(m) * 8)
    throw StoreError(origin, "stored min-hash keys have " + std::to_string(bytes.size()) +
                                 " bytes, expected " + std::to_string(m * 8) +
                                 " (database is corrupt)");
  std::vector<std::uint64_t> keys(m, 0);
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < 8; ++k)
      keys[i] |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes[i * 8 + k])) << (8 * k);
  return keys;
}

StoreHeader decode_header(long long schema_version, const std::string& params,
                          const std::string& normalization, long long bands, long long rows,
                          double threshold, const std::string& location) {
  if (schema_version != kStoreSchemaVersion)
    throw StoreError(location, "database schema version " + std::to_string(schema_version) +
                                   " is not supported (this build reads version " +
                                   std::to_string(kStoreSchemaVersion) + ")");
  StoreHeader h;
  h.schema_version = static_cast<int>(schema_version);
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

Fingerprint decode_stored_fingerprint(const std::string& blob, const std::string& location,
                                      const std::string& name) {
  const std::string origin = location + ": shape '" + name + "'";
  std::vector<Fingerprint> scales = decode_fingerprint(blob, origin);
  if (scales.size() != 1) throw StoreError(origin, "stored fingerprint has several scales");
  return std::move(scales[0]);
}

std::vector<long long> bucket_columns(const std::vector<std::uint64_t>& keys, const LshBands& b) {
  std::vector<long long> out;
  for (std::uint64_t k : band_keys(keys, b)) out.push_back(std::bit_cast<long long>(k));
  return out;
}

}  // namespace shapeprint
