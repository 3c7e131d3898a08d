// The .fp file: a versioned little-endian binary format (documented in docs/file-format.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

/// Version 3 added the algorithm field, 4 the spin-image beta, 5 the patch size and cloud link
/// factor, 6 the entry form; versions 2 to 5 are still read with what their fields meant then
/// (read_params; their entries are whole).
constexpr std::uint32_t kFingerprintFormatVersion = 6;
constexpr std::uint32_t kOldestReadableFormatVersion = 2;

/// Writes a multi-scale fingerprint: one fingerprint per shingle radius (paper, Section 5.1), all
/// of one shape. Atomic (a temporary file, then renamed). Throws InputError on I/O failure and
/// std::invalid_argument for no scales or scales of different shapes.
void write_fingerprint(const std::vector<Fingerprint>& scales, const std::string& path);
void write_fingerprint(const Fingerprint& fingerprint, const std::string& path);

/// Every scale in the file, in the order written. Throws InputError for a missing file, bad
/// magic, another format version, truncation, a checksum mismatch or an invalid header.
std::vector<Fingerprint> read_fingerprint_scales(const std::string& path);

/// The format version the file at `path` was written in (its header; the same errors as
/// read_fingerprint_scales for a file that is not a readable fingerprint).
std::uint32_t fingerprint_file_version(const std::string& path);

/// Whether `path` names a fingerprint file (by its ".fp" extension), not a mesh or scan.
bool is_fingerprint_file(const std::string& path);

/// Throws InputError naming `path` unless `scales` is a single-scale fingerprint.
void require_single_scale(const std::vector<Fingerprint>& scales, const std::string& path);

/// A single-scale fingerprint; throws InputError when the file holds several scales.
Fingerprint read_fingerprint(const std::string& path);

/// The bytes of a .fp file (the layout of docs/file-format.md), and back. `origin` names the
/// source (a file, or a database row) in the InputError thrown for any defect read_* reports.
std::string encode_fingerprint(const std::vector<Fingerprint>& scales);
std::vector<Fingerprint> decode_fingerprint(const std::string& bytes, const std::string& origin);

/// One parameter header on its own (magic, format version, the per-scale parameter block): how a
/// database records the parameters fixed at its creation.
std::string encode_parameters(const FingerprintParams& params);
FingerprintParams decode_parameters(const std::string& bytes, const std::string& origin);

/// Header, summary and (when `with_entries`) the m entries as JSON.
nlohmann::json to_json(const Fingerprint& fingerprint, bool with_entries);

/// One scale: as above. Several: format_version, name, and "scales", a list of the above.
nlohmann::json to_json(const std::vector<Fingerprint>& scales, bool with_entries);

}  // namespace shapeprint
