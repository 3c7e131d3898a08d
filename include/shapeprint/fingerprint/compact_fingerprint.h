// The compact form of a fingerprint, what a store keeps per shape (docs/database.md): each
// winner's key cut to its b low bits after mixing (b-bit min-hash, Li and König 2010), and the
// shingle centres and normals quantised within the box of the centres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

/// Bits kept of each key. b = 16 kept every retrieval figure of the 63 labelled shared shapes
/// and the estimate's error (docs/performance.md, "How many bits of each min-hash key"); two
/// different winners then agree by chance with probability 2^-16, below the estimate's printed
/// precision, so the share of equal keys is used as it is.
constexpr int kCompactKeyBits = 16;

/// SplitMix64's finaliser, a bijection that spreads every bit of a key over its low bits: keys are
/// Rabin hashes, linear over GF(2), so the raw low bits of similar signatures are correlated.
std::uint64_t mixed_key(std::uint64_t key);

/// The compact key of a full key (occurrence_key): the low kCompactKeyBits bits of mixed_key.
inline std::uint64_t compact_key(std::uint64_t key) {
  return mixed_key(key) & ((std::uint64_t{1} << kCompactKeyBits) - 1);
}

/// `fingerprint` with every winner replaced by its compact key (in `hash`, occurrence 1) and
/// key_bits = kCompactKeyBits; centres and normals unchanged. A compact one is returned as it is.
Fingerprint compact_form(const Fingerprint& fingerprint);

/// How a fingerprint keeps its m entries (in memory, in a .fp file, in a store): whole (44 bytes:
/// the 64-bit winner, occurrence, multiplicity, sample number, centre and normal), compact
/// (compact_fingerprint.h: a 16-bit key and 9 bytes of quantised location), or the compact keys
/// alone.
enum class EntryForm : std::uint8_t { Whole = 0, Compact = 1, KeysOnly = 2 };
std::string to_string(EntryForm form);  ///< "whole", "compact", "keys-only"
/// The form of a name to_string gives; std::invalid_argument for another.
EntryForm entry_form_from_string(const std::string& name);
/// The form `fingerprint` is in (from key_bits and has_locations).
EntryForm entry_form(const Fingerprint& fingerprint);
/// `fingerprint` in `form`: compact forms from whole ones (compact_form, locations dropped for
/// keys only); std::invalid_argument for whole entries from a compact fingerprint.
Fingerprint in_entry_form(const Fingerprint& fingerprint, EntryForm form);

/// The m compact keys, 2 little-endian bytes each, and back into `fingerprint.entries` (sized m
/// by the caller); InputError naming `origin` on a bad size.
std::string encode_compact_keys(const Fingerprint& compact);
void decode_compact_keys(const std::string& bytes, Fingerprint& compact, const std::string& origin);

/// Bytes of the quantised locations of m entries: the box of the centres (6 floats), then per
/// entry the centre as 3 u16 within the box and the unit normal as two 12-bit octahedral
/// coordinates. Errors: at most 1/131070 of the box's extent per axis, and about 0.03 degrees.
constexpr std::size_t compact_locations_size(std::size_t m) { return 24 + 9 * m; }
std::string encode_locations(const std::vector<MinHashEntry>& entries);
/// Into `entries` (sized m by the caller). Entries with equal codes come from one shingle and
/// get one shingle index (the original indices are not kept); InputError naming `origin` on a bad
/// size.
void decode_locations(const std::string& bytes, std::vector<MinHashEntry>& entries,
                      const std::string& origin);

}  // namespace shapeprint
