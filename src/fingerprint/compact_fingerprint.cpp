#include "shapeprint/fingerprint/compact_fingerprint.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

constexpr int kNormalBits = 12;
constexpr float kNormalLevels = (1 << kNormalBits) - 1;

float sign_of(float x) { return x < 0 ? -1.0f : 1.0f; }

/// Octahedral coordinates of a unit vector in [-1, 1]^2 (Meyer et al. 2010).
Eigen::Vector2f octahedral(const Eigen::Vector3f& n) {
  const float l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  if (!(l1 > 0)) return {0, 0};
  Eigen::Vector2f p(n.x() / l1, n.y() / l1);
  if (n.z() < 0)
    p = {(1 - std::abs(p.y())) * sign_of(p.x()), (1 - std::abs(p.x())) * sign_of(p.y())};
  return p;
}

Eigen::Vector3f from_octahedral(const Eigen::Vector2f& p) {
  Eigen::Vector3f n(p.x(), p.y(), 1 - std::abs(p.x()) - std::abs(p.y()));
  if (n.z() < 0)
    n.head<2>() = Eigen::Vector2f((1 - std::abs(p.y())) * sign_of(p.x()),
                                  (1 - std::abs(p.x())) * sign_of(p.y()));
  return n.normalized();
}

std::uint32_t quantise(float x, float lo, float extent, float levels) {
  if (!(extent > 0)) return 0;
  return static_cast<std::uint32_t>(
      std::lround(std::clamp((x - lo) / extent, 0.0f, 1.0f) * levels));
}

void put_u16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}

std::uint32_t byte_at(const std::string& s, std::size_t i) {
  return static_cast<std::uint8_t>(s[i]);
}

void put_float(std::string& out, float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  for (int k = 0; k < 4; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xff);
}

float float_at(const std::string& s, std::size_t i) {
  std::uint32_t bits = 0;
  for (int k = 0; k < 4; ++k) bits |= byte_at(s, i + k) << (8 * k);
  return std::bit_cast<float>(bits);
}

}  // namespace

std::uint64_t mixed_key(std::uint64_t key) {
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ULL;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebULL;
  return key ^ (key >> 31);
}

Fingerprint compact_form(const Fingerprint& fingerprint) {
  if (fingerprint.key_bits == kCompactKeyBits) return fingerprint;
  Fingerprint out = fingerprint;
  for (MinHashEntry& e : out.entries) {
    e.hash = compact_key(occurrence_key(e.hash, e.occurrence));
    e.occurrence = 1;
  }
  out.key_bits = kCompactKeyBits;
  return out;
}

EntryForm entry_form(const Fingerprint& fp) {
  if (fp.key_bits == 64 && fp.has_locations) return EntryForm::Whole;
  if (fp.key_bits != kCompactKeyBits)
    throw std::invalid_argument("fingerprint '" + fp.name + "' has " + std::to_string(fp.key_bits) +
                                "-bit keys without locations: no .fp entry form holds that");
  return fp.has_locations ? EntryForm::Compact : EntryForm::KeysOnly;
}

std::string to_string(EntryForm form) {
  switch (form) {
    case EntryForm::Whole:
      return "whole";
    case EntryForm::Compact:
      return "compact";
    case EntryForm::KeysOnly:
      return "keys-only";
  }
  return "?";
}

EntryForm entry_form_from_string(const std::string& name) {
  for (EntryForm form : {EntryForm::Whole, EntryForm::Compact, EntryForm::KeysOnly})
    if (to_string(form) == name) return form;
  throw std::invalid_argument("entries must be 'whole', 'compact' or 'keys-only', not '" + name +
                              "'");
}

Fingerprint in_entry_form(const Fingerprint& fp, EntryForm form) {
  if (form == EntryForm::Whole) {
    if (entry_form(fp) != EntryForm::Whole)
      throw std::invalid_argument("fingerprint '" + fp.name +
                                  "' is compact: its whole entries are not kept");
    return fp;
  }
  Fingerprint out = compact_form(fp);
  if (form == EntryForm::KeysOnly) {
    out.has_locations = false;
    for (MinHashEntry& e : out.entries) e.centre.setZero(), e.normal.setZero(), e.shingle = 0;
  }
  return out;
}

std::string encode_compact_keys(const Fingerprint& compact) {
  if (compact.key_bits != kCompactKeyBits)
    throw std::invalid_argument("encode_compact_keys needs a compact fingerprint");
  std::string out;
  out.reserve(2 * compact.entries.size());
  for (const MinHashEntry& e : compact.entries) put_u16(out, static_cast<std::uint32_t>(e.hash));
  return out;
}

void decode_compact_keys(const std::string& bytes, Fingerprint& compact,
                         const std::string& origin) {
  if (bytes.size() != 2 * compact.entries.size())
    throw InputError(origin, "compact keys have " + std::to_string(bytes.size()) +
                                 " bytes, expected " + std::to_string(2 * compact.entries.size()) +
                                 " (corrupt)");
  for (std::size_t j = 0; j < compact.entries.size(); ++j) {
    compact.entries[j].hash = byte_at(bytes, 2 * j) | byte_at(bytes, 2 * j + 1) << 8;
    compact.entries[j].occurrence = 1;
  }
  compact.key_bits = kCompactKeyBits;
}

std::string encode_locations(const std::vector<MinHashEntry>& entries) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(0), hi = lo;
  if (!entries.empty()) lo = hi = entries[0].centre;
  for (const MinHashEntry& e : entries) lo = lo.cwiseMin(e.centre), hi = hi.cwiseMax(e.centre);
  const Eigen::Vector3f extent = hi - lo;
  std::string out;
  out.reserve(compact_locations_size(entries.size()));
  for (int k = 0; k < 3; ++k) put_float(out, lo[k]);
  for (int k = 0; k < 3; ++k) put_float(out, extent[k]);
  for (const MinHashEntry& e : entries) {
    for (int k = 0; k < 3; ++k) put_u16(out, quantise(e.centre[k], lo[k], extent[k], 65535));
    const Eigen::Vector2f p = octahedral(e.normal);
    const std::uint32_t u = quantise(p.x(), -1, 2, kNormalLevels),
                        v = quantise(p.y(), -1, 2, kNormalLevels);
    out += static_cast<char>(u & 0xff);
    out += static_cast<char>((u >> 8) | ((v & 0xf) << 4));
    out += static_cast<char>(v >> 4);
  }
  return out;
}

void decode_locations(const std::string& bytes, std::vector<MinHashEntry>& entries,
                      const std::string& origin) {
  if (bytes.size() != compact_locations_size(entries.size()))
    throw InputError(
        origin, "shingle locations have " + std::to_string(bytes.size()) + " bytes, expected " +
                    std::to_string(compact_locations_size(entries.size())) + " (corrupt)");
  Eigen::Vector3f lo, extent;
  for (int k = 0; k < 3; ++k)
    lo[k] = float_at(bytes, 4 * k), extent[k] = float_at(bytes, 12 + 4 * k);
  std::map<std::string, std::uint32_t> shingle_of_code;
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const std::size_t at = 24 + 9 * j;
    MinHashEntry& e = entries[j];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t q = byte_at(bytes, at + 2 * k) | byte_at(bytes, at + 2 * k + 1) << 8;
      e.centre[k] = lo[k] + extent[k] * static_cast<float>(q) / 65535.0f;
    }
    const std::uint32_t u = byte_at(bytes, at + 6) | (byte_at(bytes, at + 7) & 0xf) << 8,
                        v = byte_at(bytes, at + 7) >> 4 | byte_at(bytes, at + 8) << 4;
    e.normal = from_octahedral({static_cast<float>(u) / kNormalLevels * 2 - 1,
                                static_cast<float>(v) / kNormalLevels * 2 - 1});
    const auto [it, added] = shingle_of_code.emplace(
        bytes.substr(at, 9), static_cast<std::uint32_t>(shingle_of_code.size()));
    e.shingle = it->second;
  }
}

}  // namespace shapeprint
