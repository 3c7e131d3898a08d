#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scratch.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

using namespace shapeprint;
namespace fs = std::filesystem;

namespace {

Fingerprint sample_fingerprint(int m, std::uint64_t seed) {
  ParameterRequest request;
  request.base.m = m;
  request.base.seed = seed;
  Fingerprint fp;
  fp.params = resolve_parameters(request, 1.0);
  fp.name = "sample";
  fp.num_shingles = 123;
  fp.num_distinct = 99;
  fp.area = 2.5;
  std::vector<std::uint64_t> hashes;
  for (int i = 0; i < 123; ++i)
    hashes.push_back(static_cast<std::uint64_t>(i % 99) * 0x9e3779b97f4a7c15ULL);
  std::vector<SurfacePoint> samples(hashes.size());
  std::vector<Eigen::Vector3d> normals(hashes.size(), Eigen::Vector3d::UnitY());
  for (std::size_t i = 0; i < samples.size(); ++i)
    samples[i].position = Eigen::Vector3d(i, 2.0 * i, 0.5);
  fp.entries = min_hash(hashes, samples, normals, MinHashFamily(m, seed));
  return fp;
}

fs::path scratch(const std::string& name) { return fixtures::scratch_dir() / name; }

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

void expect_read_error(const fs::path& p, const std::string& what) {
  try {
    read_fingerprint(p.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::string message = e.what();
    EXPECT_NE(message.find(p.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

/// Expects comparing `a` with `b` to throw IncompatibleError naming every one of `differences`.
void expect_incompatible(const Fingerprint& a, const Fingerprint& b,
                         std::initializer_list<std::string> differences) {
  try {
    estimate_resemblance(a, b);
    FAIL() << "compared fingerprints that differ in " << *differences.begin();
  } catch (const IncompatibleError& e) {
    for (const std::string& d : differences)
      EXPECT_NE(std::string(e.what()).find(d), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(FingerprintFile, RoundTripKeepsEverything) {
  Fingerprint fp = sample_fingerprint(64, 5);
  auto p = scratch("round.fp");
  write_fingerprint(fp, p.string());
  Fingerprint back = read_fingerprint(p.string());
  EXPECT_EQ(back.params, fp.params);
  EXPECT_EQ(back.name, fp.name);
  EXPECT_EQ(back.num_shingles, fp.num_shingles);
  EXPECT_EQ(back.area, fp.area);
  ASSERT_EQ(back.entries.size(), fp.entries.size());
  for (std::size_t j = 0; j < fp.entries.size(); ++j) {
    EXPECT_EQ(back.entries[j].hash, fp.entries[j].hash);
    EXPECT_EQ(back.entries[j].rank, fp.entries[j].rank);
    EXPECT_EQ(back.entries[j].occurrence, fp.entries[j].occurrence);
    EXPECT_EQ(back.entries[j].multiplicity, fp.entries[j].multiplicity);
    EXPECT_EQ(back.entries[j].centre, fp.entries[j].centre);
  }
  EXPECT_DOUBLE_EQ(estimate_resemblance(back, fp).resemblance, 1.0);
  EXPECT_EQ(back.params.algorithm, kAlgorithmVersion);
  // Header: magic, version 6, little-endian.
  std::string bytes = read_bytes(p);
  EXPECT_EQ(bytes.substr(0, 7), "SHPPRNT");
  EXPECT_EQ(bytes[8], 6);
  EXPECT_EQ(bytes[9], 0);
  // magic, version, scale count, name; per scale header, summary, count, entry form, entries;
  // checksum.
  EXPECT_EQ(bytes.size(), 8u + 4 + 4 + 4 + fp.name.size() + 105 + 24 + 4 + 1 + 64u * 44 + 8);
}

/// The little-endian value of type T at `offset` of `bytes`.
template <typename T>
T field_at(const std::string& bytes, std::size_t offset) {
  static_assert(std::endian::native == std::endian::little, "the test reads little-endian");
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

TEST(FingerprintFile, FieldsLieAtTheDocumentedOffsets) {
  // Every header field set to a value of its own, so a swapped or shifted field shows
  // (docs/file-format.md: file header, then per scale offsets 0-133, then 44-byte entries).
  Fingerprint fp = sample_fingerprint(3, 77);
  FingerprintParams& p = fp.params;
  p.sampling.delta = 0.125, p.shingles.rho = 2.5;
  p.sampling.method = Sampler::PoissonDisk;
  p.shingles.flip_normals = true;
  p.signature.code = SignatureCode::SignProjections, p.signature.projection_bits = 21;
  p.sampling.repulsion_iterations = 13;
  p.measure.spacing = 0.0625, p.shingles.normal_radius = 0.375;
  p.measure.patch_size = 0.3125, p.measure.cloud_link_factor = 2.25;
  p.spin.alpha_bins = 5, p.spin.beta_bins = 7, p.spin.bits_per_bin = 3, p.spin.bin_step = 0.75;
  p.spin.beta = SpinBeta::Height;
  p.rabin.bits = 61, p.rabin.polynomial = 0x1234567;
  fp.name = "layout";
  const fs::path path = scratch("layout.fp");
  write_fingerprint(fp, path.string());
  const std::string b = read_bytes(path);
  ASSERT_EQ(b.size(), 20 + 6 + 134 + 44 * 3 + 8u);
  EXPECT_EQ(b.substr(0, 8), std::string("SHPPRNT\0", 8));
  EXPECT_EQ(field_at<std::uint32_t>(b, 8), 6u);
  EXPECT_EQ(field_at<std::uint32_t>(b, 12), 1u);
  EXPECT_EQ(field_at<std::uint32_t>(b, 16), 6u);
  EXPECT_EQ(b.substr(20, 6), "layout");
  const std::size_t s = 26;
  EXPECT_EQ(field_at<std::uint64_t>(b, s + 0), 77u);
  EXPECT_EQ(field_at<double>(b, s + 8), 0.125);
  EXPECT_EQ(field_at<double>(b, s + 16), 2.5);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 24), 1);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 25), 1);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 26), 1);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 27), 21);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 28), 13u);
  EXPECT_EQ(field_at<double>(b, s + 32), 0.0625);
  EXPECT_EQ(field_at<double>(b, s + 40), 0.375);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 48), 5u);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 52), 7u);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 56), 3u);
  EXPECT_EQ(field_at<double>(b, s + 60), 0.75);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 68), 61u);
  EXPECT_EQ(field_at<std::uint64_t>(b, s + 72), 0x1234567u);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 80), 3u);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 84), kAlgorithmVersion);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 88), 1);
  EXPECT_EQ(field_at<double>(b, s + 89), 0.3125);
  EXPECT_EQ(field_at<double>(b, s + 97), 2.25);
  EXPECT_EQ(field_at<std::uint64_t>(b, s + 105), 123u);
  EXPECT_EQ(field_at<std::uint64_t>(b, s + 113), 99u);
  EXPECT_EQ(field_at<double>(b, s + 121), 2.5);
  EXPECT_EQ(field_at<std::uint32_t>(b, s + 129), 3u);
  EXPECT_EQ(field_at<std::uint8_t>(b, s + 133), 0);  // whole entries
  for (int j = 0; j < 3; ++j) {
    const MinHashEntry& e = fp.entries[j];
    const std::size_t at = s + 134 + 44 * j;
    EXPECT_EQ(field_at<std::uint64_t>(b, at), e.hash);
    EXPECT_EQ(field_at<std::uint32_t>(b, at + 8), e.occurrence);
    EXPECT_EQ(field_at<std::uint32_t>(b, at + 12), e.multiplicity);
    EXPECT_EQ(field_at<std::uint32_t>(b, at + 16), e.shingle);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(field_at<float>(b, at + 20 + 4 * k), e.centre[k]);
      EXPECT_EQ(field_at<float>(b, at + 32 + 4 * k), e.normal[k]);
    }
  }
}

TEST(FingerprintFile, SignatureCodeRoundTripsAndMustAgree) {
  auto p = scratch("lsh.fp");
  Fingerprint fp = sample_fingerprint(32, 1);
  fp.params.signature.code = SignatureCode::SignProjections;
  fp.params.signature.projection_bits = 20;
  write_fingerprint(fp, p.string());
  const Fingerprint back = read_fingerprint(p.string());
  EXPECT_EQ(back.params.signature.code, SignatureCode::SignProjections);
  EXPECT_EQ(back.params.signature.projection_bits, 20);
  expect_incompatible(back, sample_fingerprint(32, 1), {"signature_code"});
}

TEST(FingerprintFile, MultiScaleFilesKeepEveryScaleAndCompareScaleByScale) {
  auto p = scratch("multi.fp");
  std::vector<Fingerprint> scales = {sample_fingerprint(32, 1), sample_fingerprint(32, 2)};
  scales[1].params.shingles.rho *= 2;
  write_fingerprint(scales, p.string());
  const auto back = read_fingerprint_scales(p.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].params.shingles.rho, scales[1].params.shingles.rho);
  EXPECT_EQ(back[1].entries[5].hash, scales[1].entries[5].hash);
  const MultiScaleEstimate self = estimate_resemblance(back, scales);
  EXPECT_DOUBLE_EQ(self.combined, 1.0);
  EXPECT_EQ(self.m, 64);
  // A single-scale reader refuses it; a single-scale fingerprint does not compare with it.
  expect_read_error(p, "multi-scale");
  EXPECT_THROW(estimate_resemblance(back, {scales[0]}), IncompatibleError);
  // The same scales in the other order are not comparable (rho differs scale by scale).
  EXPECT_THROW(estimate_resemblance(back, {scales[1], scales[0]}), IncompatibleError);
}

TEST(FingerprintFile, CorruptByteFailsChecksum) {
  auto p = scratch("corrupt.fp");
  write_fingerprint(sample_fingerprint(32, 1), p.string());
  std::string bytes = read_bytes(p);
  bytes[bytes.size() - 50] ^= 0x40;
  write_bytes(p, bytes);
  expect_read_error(p, "checksum");
}

TEST(FingerprintFile, TruncatedFile) {
  auto p = scratch("truncated.fp");
  write_fingerprint(sample_fingerprint(32, 1), p.string());
  std::string bytes = read_bytes(p);
  write_bytes(p, bytes.substr(0, bytes.size() - 100));
  expect_read_error(p, "truncated");
}

namespace {

/// Decodes `bytes` with 24 MB more address space than the process has: 0 when refused as
/// truncated, 1 for another error, 2 when memory ran out, 3 when accepted.
int decode_with_little_memory(const std::string& bytes) {
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  const rlim_t limit = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (24 << 20);
  const rlimit bound{limit, limit};
  setrlimit(RLIMIT_AS, &bound);
  try {
    decode_fingerprint(bytes, "large.fp");
  } catch (const InputError& e) {
    return std::string(e.what()).find("truncated") != std::string::npos ? 0 : 1;
  } catch (const std::bad_alloc&) {
    return 2;
  }
  return 3;
}

}  // namespace

TEST(FingerprintFile, ATruncatedFileIsRefusedBeforeItsEntriesAreAllocated) {
  // A 1 kB file whose header says m = 10^6 must be refused from its size, not after allocating
  // 10^6 entries (56 MB): the fuzzer spent most of its time on such inputs.
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the address sanitizer reserves far more address space than the limit";
#else
  Fingerprint fp;
  fp.params = sample_fingerprint(1, 1).params;
  fp.params.m = kMaxFingerprintLength;
  fp.name = "large";
  fp.entries.resize(kMaxFingerprintLength);
  auto p = scratch("large.fp");
  write_fingerprint(fp, p.string());
  const std::string head = read_bytes(p).substr(0, 1000);
  fp.entries.clear();
  fp.entries.shrink_to_fit();
  EXPECT_EXIT(std::_Exit(decode_with_little_memory(head)), testing::ExitedWithCode(0), "");
#endif
}

TEST(FingerprintFile, OtherVersionIsRefused) {
  auto p = scratch("version.fp");
  write_fingerprint(sample_fingerprint(32, 1), p.string());
  std::string bytes = read_bytes(p);
  bytes[8] = 1;
  write_bytes(p, bytes);
  expect_read_error(p, "version 1");
}

namespace {

/// `fp` written in an older format, re-checksummed: the version 6 layout without its entry form
/// and the fields after m that the older version lacks (5: none; 4: the patch fields; 3: the beta
/// code too; 2: the algorithm too).
std::filesystem::path older_file(const Fingerprint& fp, int version) {
  std::string bytes = encode_fingerprint({fp});
  const std::size_t algorithm_at = 8 + 4 + 4 + 4 + fp.name.size() + 84;
  bytes.erase(algorithm_at + 49, 1);  // the entry form, after the summary and the count
  const std::size_t kept = version == 5   ? 21
                           : version == 4 ? 5
                           : version == 3 ? 4
                                          : 0;  // bytes kept after m
  bytes.erase(algorithm_at + kept, 21 - kept);
  bytes[8] = static_cast<char>(version);
  bytes.resize(bytes.size() - 8);
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64, docs/file-format.md
  for (char c : bytes) h = (h ^ static_cast<std::uint8_t>(c)) * 0x100000001b3ULL;
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>(h >> (8 * i) & 0xff));
  auto p = scratch("version" + std::to_string(version) + ".fp");
  write_bytes(p, bytes);
  return p;
}

}  // namespace

TEST(FingerprintFile, VersionFiveFileIsReadWithWholeEntries) {
  const Fingerprint fp = sample_fingerprint(16, 3);
  const std::string path = older_file(fp, 5).string();
  EXPECT_EQ(fingerprint_file_version(path), 5u);
  const Fingerprint back = read_fingerprint(path);
  EXPECT_EQ(entry_form(back), EntryForm::Whole);
  EXPECT_EQ(back.params, fp.params);
  EXPECT_DOUBLE_EQ(estimate_resemblance(back, fp).resemblance, 1.0);
}

TEST(FingerprintFile, CompactAndKeysOnlyFilesKeepWhatTheirFormHoldsAndMeetOnlyTheirForm) {
  const Fingerprint fp = sample_fingerprint(64, 5);
  const std::size_t header = 8u + 4 + 4 + 4 + fp.name.size() + 105 + 24 + 4 + 1, checksum = 8;
  for (EntryForm form : {EntryForm::Compact, EntryForm::KeysOnly}) {
    SCOPED_TRACE(to_string(form));
    const Fingerprint made = in_entry_form(fp, form);
    auto p = scratch(to_string(form) + ".fp");
    write_fingerprint(made, p.string());
    const std::string bytes = read_bytes(p);
    EXPECT_EQ(bytes[header - 1], static_cast<char>(form));
    EXPECT_EQ(bytes.size(),
              header + 2 * 64 + (form == EntryForm::Compact ? 24 + 9 * 64 : 0) + checksum);
    const Fingerprint back = read_fingerprint(p.string());
    EXPECT_EQ(entry_form(back), form);
    EXPECT_EQ(back.num_distinct, fp.num_distinct);
    EXPECT_DOUBLE_EQ(estimate_resemblance(back, made).resemblance, 1.0);
    if (form == EntryForm::Compact) {  // within the quantisation of the centres' box
      Eigen::Vector3f lo = fp.entries[0].centre, hi = lo;
      for (const MinHashEntry& e : fp.entries)
        lo = lo.cwiseMin(e.centre), hi = hi.cwiseMax(e.centre);
      for (std::size_t j = 0; j < fp.entries.size(); ++j)
        EXPECT_LE((back.entries[j].centre - fp.entries[j].centre).norm(),
                  (hi - lo).norm() / 131070 * 1.0001);
    }
    EXPECT_THROW(estimate_resemblance(back, fp), IncompatibleError);
    EXPECT_THROW(in_entry_form(back, EntryForm::Whole), std::invalid_argument);
    // An unknown form is refused, naming the file (the checksum fixed up first).
    std::string bad = bytes.substr(0, bytes.size() - 8);
    bad[header - 1] = 7;
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : bad) h = (h ^ static_cast<std::uint8_t>(c)) * 0x100000001b3ULL;
    for (int i = 0; i < 8; ++i) bad.push_back(static_cast<char>(h >> (8 * i) & 0xff));
    auto q = scratch("bad_form.fp");
    write_bytes(q, bad);
    expect_read_error(q, "entry form 7");
  }
}

TEST(FingerprintFile, VersionFourFileHasQuarterRhoPatchesAndOtherPatchesAreRefused) {
  const Fingerprint fp = sample_fingerprint(32, 1);
  const Fingerprint old = read_fingerprint(older_file(fp, 4).string());
  EXPECT_EQ(old.params.measure.patch_size, 0.25 * old.params.shingles.rho);
  EXPECT_EQ(old.params.measure.cloud_link_factor, 3.0);
  EXPECT_DOUBLE_EQ(estimate_resemblance(old, fp).resemblance, 1.0);
  Fingerprint finer = fp;
  finer.params.measure.patch_size /= 2;
  expect_incompatible(old, finer, {"patch_size"});
  Fingerprint linked = fp;
  linked.params.measure.cloud_link_factor = 2;
  expect_incompatible(old, linked, {"cloud_link_factor 3 vs 2"});
}

TEST(FingerprintFile, VersionThreeFileHasAngleSpinImagesAndTheHeightVariantIsRefused) {
  const Fingerprint fp = sample_fingerprint(32, 1);
  const Fingerprint old = read_fingerprint(older_file(fp, 3).string());
  EXPECT_EQ(old.params.spin.beta, SpinBeta::Angle);
  EXPECT_DOUBLE_EQ(estimate_resemblance(old, fp).resemblance, 1.0);
  Fingerprint height = fp;
  height.params.spin.beta = SpinBeta::Height;
  auto p = scratch("height.fp");
  write_fingerprint(height, p.string());
  EXPECT_EQ(read_fingerprint(p.string()).params.spin.beta, SpinBeta::Height);
  expect_incompatible(old, height, {"spin_beta"});
}

TEST(FingerprintFile, VersionTwoFileIsReadAsTheOldAlgorithmAndRefusesNewFingerprints) {
  const Fingerprint fp = sample_fingerprint(32, 1);
  const Fingerprint old = read_fingerprint(older_file(fp, 2).string());
  EXPECT_EQ(old.params.algorithm, 1u);
  EXPECT_EQ(old.entries.size(), fp.entries.size());
  expect_incompatible(old, fp, {"algorithm 1 vs " + std::to_string(kAlgorithmVersion)});
}

TEST(FingerprintFile, FingerprintOfAnEarlierAlgorithmRefusesTheCurrentOne) {
  // Algorithm 2 computed spin images in double precision: at fine quantisation its signatures
  // differ from today's, so its files must not meet new ones.
  const Fingerprint fp = sample_fingerprint(32, 1);
  Fingerprint earlier = fp;
  earlier.params.algorithm = kAlgorithmVersion - 1;
  auto p = scratch("earlier.fp");
  write_fingerprint(earlier, p.string());
  const Fingerprint back = read_fingerprint(p.string());
  EXPECT_EQ(back.params.algorithm, kAlgorithmVersion - 1);
  expect_incompatible(back, fp,
                      {"algorithm " + std::to_string(kAlgorithmVersion - 1) + " vs " +
                       std::to_string(kAlgorithmVersion)});
}

TEST(FingerprintFile, NotAFingerprint) {
  auto p = scratch("text.fp");
  write_bytes(p, "hello world, this is not a fingerprint");
  expect_read_error(p, "bad magic");
  expect_read_error(scratch("missing.fp"), "no such file");
}

TEST(FingerprintFile, IncompatibleHeadersNameTheDifference) {
  Fingerprint a = sample_fingerprint(32, 1), b = sample_fingerprint(32, 1);
  a.params.sampling.delta = 0.0227;
  b.params.shingles.rho = 2 * a.params.shingles.rho;
  b.params.sampling.delta = std::nextafter(0.0227, 1.0);  // differs in the last bit only
  // Values that differ in the first six digits print as %g does; values that would print alike
  // print in their shortest exact form, all digits where they differ.
  expect_incompatible(a, b, {"rho 0.25 vs 0.5", "delta 0.0227 vs 0.022700000000000005"});
  a.params.sampling.delta = 0.0672 + 1e-17;  // a relative delta times a diagonal, say
  ASSERT_NE(shortest(a.params.sampling.delta), "0.0672");
  b.params.sampling.delta = 0.0704;
  expect_incompatible(a, b, {"rho 0.25 vs 0.5", "delta 0.0672 vs 0.0704"});
}

TEST(FingerprintFile, JsonHasHeaderAndEntries) {
  auto j = to_json(sample_fingerprint(16, 1), true);
  EXPECT_EQ(j["format_version"], 6);
  EXPECT_EQ(j["entries_form"], "whole");
  EXPECT_EQ(j["parameters"]["patch_size"], 0.25 * j["parameters"]["rho"].get<double>());
  EXPECT_EQ(j["parameters"]["spin_image"]["beta"], "angle");
  EXPECT_EQ(j["parameters"]["algorithm"], kAlgorithmVersion);
  EXPECT_EQ(j["parameters"]["m"], 16);
  EXPECT_EQ(j["entries"].size(), 16u);
  EXPECT_TRUE(j["entries"][0].contains("centre"));
}

TEST(AtomicFile, AFailedWriteKeepsThePreviousFileAndLeavesNothingBehind) {
  const fs::path folder = fixtures::scratch_dir() / "atomic";
  fs::create_directories(folder);
  const std::string path = (folder / "shape.fp").string();
  const Fingerprint fp = sample_fingerprint(20, 3);
  write_fingerprint(fp, path);
  const std::string before = read_bytes(path);
  // A writer that dies half-way (an exception here; a kill behaves the same for the final name).
  EXPECT_THROW(write_atomically(path,
                                [](const std::string& temporary) {
                                  std::ofstream(temporary) << "half a fingerprint";
                                  throw std::runtime_error("interrupted");
                                }),
               std::runtime_error);
  EXPECT_EQ(read_bytes(path), before);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left
  // A writer that finishes replaces the file; the temporary keeps the extension.
  write_atomically(path, [&](const std::string& temporary) {
    EXPECT_EQ(fs::path(temporary).extension(), ".fp");
    EXPECT_EQ(fs::path(temporary).parent_path(), folder);
    std::ofstream(temporary) << "new";
  });
  EXPECT_EQ(read_bytes(path), "new");
  EXPECT_THROW(write_atomically((folder / "no" / "such" / "dir.csv").string(),
                                [](const std::string& temporary) {
                                  std::ofstream out(temporary);
                                  if (!out) throw InputError(temporary, "cannot write");
                                }),
               InputError);
}
