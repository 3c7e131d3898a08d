#include "shapeprint/store/fingerprint_store.h"

#include <stdexcept>

#include "backends.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

Fingerprint FingerprintStore::stored_form(const Fingerprint& fingerprint) const {
  return in_entry_form(fingerprint, header_.entries);
}

std::vector<std::uint64_t> FingerprintStore::stored_keys(const Fingerprint& fingerprint) const {
  return min_hash_keys(compact_form(fingerprint));
}

void FingerprintStore::require_compatible(const Fingerprint& fp) const {
  const std::vector<std::string> diff = parameter_differences(fp.params, header_.params);
  if (diff.empty() && fp.entries.size() == static_cast<std::size_t>(header_.params.m)) return;
  std::string message = "fingerprint '" + fp.name + "' was made with other parameters than " +
                        location_ + " (database vs fingerprint):";
  for (const std::string& d : parameter_differences(header_.params, fp.params))
    message += " " + d + ";";
  throw IncompatibleError(message);
}

bool is_server_location(const std::string& location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0 ||
         location.find("dbname=") != std::string::npos ||
         location.find("host=") != std::string::npos;
}

std::unique_ptr<FingerprintStore> create_store(const std::string& location,
                                               const StoreHeader& header,
                                               const StoreOptions& options) {
  if (header.entries == EntryForm::Whole)
    throw std::invalid_argument("a store keeps compact or keys-only entries, not whole ones");
  if (header.lsh.bands < 1 || header.lsh.rows < 1 ||
      header.lsh.bands * header.lsh.rows > header.params.m)
    throw std::invalid_argument("LSH bands x rows must be between 1 and m");
  return is_server_location(location) ? create_postgres_store(location, header, options)
                                      : create_sqlite_store(location, header, options);
}

std::unique_ptr<FingerprintStore> open_store(const std::string& location,
                                             const StoreOptions& options) {
  return is_server_location(location) ? open_postgres_store(location, options)
                                      : open_sqlite_store(location, options);
}

}  // namespace shapeprint
