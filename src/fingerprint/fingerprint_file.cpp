#include "shapeprint/fingerprint/fingerprint_file.h"

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/checksum.h"
#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

constexpr char kMagic[8] = {'S', 'H', 'P', 'P', 'R', 'N', 'T', '\0'};

class ByteWriter {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) { little(v, 4); }
  void u64(std::uint64_t v) { little(v, 8); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void bytes(const std::string& s) { out_ += s; }
  std::string& buffer() { return out_; }

 private:
  void little(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string out_;
};

class ByteReader {
 public:
  ByteReader(const std::string& data, std::size_t end, const std::string& path)
      : data_(data), end_(end), path_(path) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(little(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little(4)); }
  std::uint64_t u64() { return little(8); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t position() const { return pos_; }
  /// Throws unless n more bytes are there; call before allocating for what they hold.
  void need(std::size_t n) const {
    if (n > end_ - pos_) throw InputError(path_, "fingerprint file is truncated");
  }

 private:
  std::uint64_t little(int n) {
    need(n);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(data_[pos_ + i])) << (8 * i);
    pos_ += n;
    return v;
  }
  const std::string& data_;
  std::size_t end_;
  std::size_t pos_ = 0;
  const std::string& path_;
};

void write_params(ByteWriter& w, const FingerprintParams& p) {
  w.u64(p.seed);
  w.f64(p.sampling.delta);
  w.f64(p.shingles.rho);
  w.u8(static_cast<std::uint8_t>(p.sampling.method));
  w.u8(p.shingles.flip_normals ? 1 : 0);
  w.u8(static_cast<std::uint8_t>(p.signature.code));
  w.u8(static_cast<std::uint8_t>(p.signature.projection_bits));
  w.u32(static_cast<std::uint32_t>(p.sampling.repulsion_iterations));
  w.f64(p.measure.spacing);
  w.f64(p.shingles.normal_radius);
  w.u32(static_cast<std::uint32_t>(p.spin.alpha_bins));
  w.u32(static_cast<std::uint32_t>(p.spin.beta_bins));
  w.u32(static_cast<std::uint32_t>(p.spin.bits_per_bin));
  w.f64(p.spin.bin_step);
  w.u32(static_cast<std::uint32_t>(p.rabin.bits));
  w.u64(p.rabin.polynomial);
  w.u32(static_cast<std::uint32_t>(p.m));
  w.u32(p.algorithm);
  w.u8(static_cast<std::uint8_t>(p.spin.beta));
  w.f64(p.measure.patch_size);
  w.f64(p.measure.cloud_link_factor);
}

/// Version 2 files predate the algorithm field: their signatures came from algorithm 1. Versions
/// 2 and 3 predate the beta field: their spin images used the angle. Versions 2 to 4 predate the
/// patch fields: their patches were rho / 4 and clouds linked at the default factor.
FingerprintParams read_params(ByteReader& r, std::uint32_t format_version,
                              const std::string& path) {
  FingerprintParams p;
  p.seed = r.u64();
  p.sampling.delta = r.f64();
  p.shingles.rho = r.f64();
  std::uint8_t sampler = r.u8();
  std::uint8_t flip = r.u8();
  std::uint8_t kind = r.u8();
  p.signature.projection_bits = r.u8();
  if (sampler > static_cast<std::uint8_t>(Sampler::HardCore))
    throw InputError(path, "unknown sampler code " + std::to_string(sampler));
  if (kind > 1) throw InputError(path, "unknown signature code " + std::to_string(kind));
  p.signature.code = static_cast<SignatureCode>(kind);
  p.sampling.method = static_cast<Sampler>(sampler);
  p.shingles.flip_normals = flip != 0;
  p.sampling.repulsion_iterations = static_cast<int>(r.u32());
  p.measure.spacing = r.f64();
  p.shingles.normal_radius = r.f64();
  p.spin.alpha_bins = static_cast<int>(r.u32());
  p.spin.beta_bins = static_cast<int>(r.u32());
  p.spin.bits_per_bin = static_cast<int>(r.u32());
  p.spin.bin_step = r.f64();
  p.rabin.bits = static_cast<int>(r.u32());
  p.rabin.polynomial = r.u64();
  p.m = static_cast<int>(r.u32());
  p.algorithm = format_version >= 3 ? r.u32() : 1;
  const std::uint8_t beta = format_version >= 4 ? r.u8() : 0;
  if (beta > 1) throw InputError(path, "unknown spin-image beta code " + std::to_string(beta));
  p.spin.beta = static_cast<SpinBeta>(beta);
  p.measure.patch_size = format_version >= 5 ? r.f64() : 0.25 * p.shingles.rho;
  p.measure.cloud_link_factor =
      format_version >= 5 ? r.f64() : SurfaceMeasureOptions{}.cloud_link_factor;
  if (!(p.sampling.delta > 0) || !(p.shingles.rho > 0) || !(p.shingles.normal_radius > 0) ||
      !(p.measure.spacing > 0) || !(p.measure.patch_size > 0) ||
      !(p.measure.cloud_link_factor > 0) || p.m <= 0 || p.m > kMaxFingerprintLength ||
      p.rabin.bits < 8 || p.rabin.bits > 64 || p.spin.alpha_bins <= 0 || p.spin.beta_bins <= 0 ||
      p.spin.bits_per_bin <= 0 || p.spin.bits_per_bin > 16 || p.signature.projection_bits > 64 ||
      (p.signature.code == SignatureCode::SignProjections && p.signature.projection_bits < 1) ||
      p.algorithm < 1 || p.algorithm > kAlgorithmVersion)
    throw InputError(path, "fingerprint header holds invalid parameters");
  return p;
}

std::string readable_versions() {
  return std::to_string(kOldestReadableFormatVersion) + " to " +
         std::to_string(kFingerprintFormatVersion);
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path, "no such file", ErrorKind::MissingFile);
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "is a directory, not a .fp file", ErrorKind::UnreadableFile);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the file", ErrorKind::UnreadableFile);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

std::string encode_parameters(const FingerprintParams& params) {
  ByteWriter w;
  for (char c : kMagic) w.u8(static_cast<std::uint8_t>(c));
  w.u32(kFingerprintFormatVersion);
  write_params(w, params);
  return std::move(w.buffer());
}

FingerprintParams decode_parameters(const std::string& bytes, const std::string& origin) {
  if (bytes.size() < sizeof(kMagic) + 4 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw InputError(origin, "parameter block is not shapeprint's (bad magic)");
  ByteReader r(bytes, bytes.size(), origin);
  r.bytes(sizeof(kMagic));
  const std::uint32_t version = r.u32();
  if (version < kOldestReadableFormatVersion || version > kFingerprintFormatVersion)
    throw InputError(origin, "parameters of fingerprint format version " + std::to_string(version) +
                                 " are not supported (this build reads versions " +
                                 readable_versions() + ")");
  FingerprintParams p = read_params(r, version, origin);
  if (r.position() != bytes.size()) throw InputError(origin, "parameter block has trailing bytes");
  return p;
}

std::string encode_fingerprint(const std::vector<Fingerprint>& scales) {
  if (scales.empty()) throw std::invalid_argument("a fingerprint file needs at least one scale");
  ByteWriter w;
  for (char c : kMagic) w.u8(static_cast<std::uint8_t>(c));
  w.u32(kFingerprintFormatVersion);
  w.u32(static_cast<std::uint32_t>(scales.size()));
  w.u32(static_cast<std::uint32_t>(scales[0].name.size()));
  w.bytes(scales[0].name);
  for (const Fingerprint& fp : scales) {
    if (fp.name != scales[0].name)
      throw std::invalid_argument("the scales of one fingerprint file must be of one shape");
    write_params(w, fp.params);
    w.u64(fp.num_shingles);
    w.u64(fp.num_distinct);
    w.f64(fp.area);
    w.u32(static_cast<std::uint32_t>(fp.entries.size()));
    const EntryForm form = entry_form(fp);
    w.u8(static_cast<std::uint8_t>(form));
    if (form != EntryForm::Whole) {
      w.bytes(encode_compact_keys(fp));
      if (form == EntryForm::Compact) w.bytes(encode_locations(fp.entries));
      continue;
    }
    for (const MinHashEntry& e : fp.entries) {
      w.u64(e.hash);
      w.u32(e.occurrence);
      w.u32(e.multiplicity);
      w.u32(e.shingle);
      for (int i = 0; i < 3; ++i) w.f32(e.centre[i]);
      for (int i = 0; i < 3; ++i) w.f32(e.normal[i]);
    }
  }
  w.u64(fnv1a64(w.buffer(), w.buffer().size()));
  return std::move(w.buffer());
}

void write_fingerprint(const std::vector<Fingerprint>& scales, const std::string& path) {
  const std::string bytes = encode_fingerprint(scales);
  write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(path, "cannot write the fingerprint file");
  });
}

void write_fingerprint(const Fingerprint& fp, const std::string& path) {
  write_fingerprint(std::vector<Fingerprint>{fp}, path);
}

std::vector<Fingerprint> read_fingerprint_scales(const std::string& path) {
  return decode_fingerprint(read_whole_file(path), path);
}

std::uint32_t fingerprint_file_version(const std::string& path) {
  const std::string data = read_whole_file(path);
  decode_fingerprint(data, path);  // the checks of a read
  ByteReader r(data, data.size() - 8, path);
  r.bytes(sizeof(kMagic));
  return r.u32();
}

std::vector<Fingerprint> decode_fingerprint(const std::string& data, const std::string& path) {
  if (data.size() < sizeof(kMagic) + 4 || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    throw InputError(path, "not a shapeprint fingerprint (bad magic)");
  if (data.size() < sizeof(kMagic) + 4 + 8) throw InputError(path, "fingerprint file is truncated");
  ByteReader r(data, data.size() - 8, path);
  r.bytes(sizeof(kMagic));
  const std::uint32_t version = r.u32();
  if (version < kOldestReadableFormatVersion || version > kFingerprintFormatVersion)
    throw InputError(path, "fingerprint format version " + std::to_string(version) +
                               " is not supported (this build reads versions " +
                               readable_versions() + ")");
  const std::uint32_t scale_count = r.u32();
  if (scale_count == 0 || scale_count > 64)
    throw InputError(path,
                     "fingerprint file is corrupt (" + std::to_string(scale_count) + " scales)");
  const std::uint32_t name_length = r.u32();
  if (name_length > 4096) throw InputError(path, "fingerprint file is corrupt (name length)");
  const std::string name = r.bytes(name_length);
  std::vector<Fingerprint> scales(scale_count);
  for (Fingerprint& fp : scales) {
    fp.name = name;
    fp.params = read_params(r, version, path);
    fp.num_shingles = r.u64();
    fp.num_distinct = r.u64();
    fp.area = r.f64();
    const std::uint32_t count = r.u32();
    if (count != static_cast<std::uint32_t>(fp.params.m))
      throw InputError(path, "fingerprint file is corrupt (" + std::to_string(count) +
                                 " entries, header says m = " + std::to_string(fp.params.m) + ")");
    const auto form = static_cast<EntryForm>(version >= 6 ? r.u8() : 0);
    if (form != EntryForm::Whole && form != EntryForm::Compact && form != EntryForm::KeysOnly)
      throw InputError(path, "fingerprint file is corrupt (entry form " +
                                 std::to_string(static_cast<int>(form)) + ")");
    // The bytes the entries need are checked before they are allocated (a short file with a
    // large m in its header).
    constexpr std::size_t kEntryBytes = 44;  // docs/file-format.md
    r.need(form == EntryForm::Whole     ? kEntryBytes * count
           : form == EntryForm::Compact ? 2 * count + compact_locations_size(count)
                                        : 2 * count);
    fp.entries.resize(count);
    if (form != EntryForm::Whole) {
      decode_compact_keys(r.bytes(2 * count), fp, path);
      fp.has_locations = form == EntryForm::Compact;
      if (fp.has_locations)
        decode_locations(r.bytes(compact_locations_size(count)), fp.entries, path);
      continue;
    }
    const MinHashFamily family(fp.params.m, fp.params.seed);
    for (std::uint32_t j = 0; j < count; ++j) {
      MinHashEntry& e = fp.entries[j];
      e.hash = r.u64();
      e.occurrence = r.u32();
      e.multiplicity = r.u32();
      e.shingle = r.u32();
      for (int i = 0; i < 3; ++i) e.centre[i] = r.f32();
      for (int i = 0; i < 3; ++i) e.normal[i] = r.f32();
      e.rank = family.rank(static_cast<int>(j), occurrence_key(e.hash, e.occurrence));
    }
  }
  if (r.position() != data.size() - 8)
    throw InputError(path, "fingerprint file has trailing bytes");
  ByteReader checksum(data, data.size(), path);
  checksum.bytes(data.size() - 8);
  if (checksum.u64() != fnv1a64(data, data.size() - 8))
    throw InputError(path, "fingerprint checksum mismatch (file is corrupt)");
  return scales;
}

void require_single_scale(const std::vector<Fingerprint>& scales, const std::string& path) {
  if (scales.size() != 1)
    throw InputError(path, "holds a multi-scale fingerprint (" + std::to_string(scales.size()) +
                               " scales) where one scale is expected");
}

Fingerprint read_fingerprint(const std::string& path) {
  std::vector<Fingerprint> scales = read_fingerprint_scales(path);
  require_single_scale(scales, path);
  return std::move(scales[0]);
}

nlohmann::json to_json(const Fingerprint& fp, bool with_entries) {
  nlohmann::json j = {{"format_version", kFingerprintFormatVersion},
                      {"name", fp.name},
                      {"parameters", to_json(fp.params)},
                      {"entries_form", to_string(entry_form(fp))},
                      {"shingles", fp.num_shingles},
                      {"distinct_signatures", fp.num_distinct},
                      {"area", fp.area}};
  if (with_entries) {
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& e : fp.entries)
      entries.push_back({{"hash", e.hash},
                         {"occurrence", e.occurrence},
                         {"multiplicity", e.multiplicity},
                         {"shingle", e.shingle},
                         {"centre", {e.centre.x(), e.centre.y(), e.centre.z()}},
                         {"normal", {e.normal.x(), e.normal.y(), e.normal.z()}}});
    j["entries"] = entries;
  }
  return j;
}

nlohmann::json to_json(const std::vector<Fingerprint>& scales, bool with_entries) {
  if (scales.size() == 1) return to_json(scales[0], with_entries);
  nlohmann::json list = nlohmann::json::array();
  for (const Fingerprint& fp : scales) list.push_back(to_json(fp, with_entries));
  return {{"format_version", kFingerprintFormatVersion},
          {"name", scales.empty() ? "" : scales[0].name},
          {"scales", list}};
}

bool is_fingerprint_file(const std::string& path) {
  return std::filesystem::path(path).extension() == ".fp";
}

}  // namespace shapeprint
