// The .fp file: a versioned little-endian binary format (documented in docs/file-format.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

constexpr std::uint32_t kFingerprintFormatVersion = 2;

/// Writes atomically (to a temporary file, then renamed). Throws InputError on I/O failure.
void write_fingerprint(const Fingerprint& fingerprint, const std::string& path);

/// Throws InputError for a missing file, bad magic, another format version, truncation, a
/// checksum mismatch or an invalid header.
Fingerprint read_fingerprint(const std::string& path);

/// Header, summary and (when `with_entries`) the m entries as JSON.
nlohmann::json to_json(const Fingerprint& fingerprint, bool with_entries);

}  // namespace shapeprint
