// The variant test bed of `shapeprint duplicates` (issue 30): every mesh of
// bench/alignment_testbed.tsv (the same development / validation split, by model) with variants
// of it written as files — other formats, moved, rescaled, decimated, subdivided, re-meshed
// (isotropic), mirrored, noisy, cut to 70 %, merged with another model, four copies on a plate —
// and, side by side in one run,
// what finds them: a file hash (sha256), a canonical vertex hash (sorted rounded coordinates),
// Osada's D2 shape distribution and plain resemblance (each at the threshold best on the
// development half), and `duplicates` itself. Positives are (original, variant) pairs; pairs of
// two variants of one model (and a merged file with the other model's family, and the families
// of two meshes of bench/derived_models.tsv) count neither way; every other pair is a negative,
// other models of the same class among them.
//
//   build/bench/duplicates [--half dev|val|both] [--only NAME...] [--cgal DIR] [--keep DIR]
#include <openssl/sha.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "remeshed.h"
#include "report_errors.h"
#include "shapeprint/applications/find_duplicates.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/geometry/principal_axes.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"
#include "testbed_meshes.h"

using namespace shapeprint;

namespace {

struct File {
  std::string path, kind;             ///< kind "original" or the variant's
  int family = 0;                     ///< index of the model it was made from
  int other_family = -1;              ///< a merged file's second model
  std::vector<int> derived_families;  ///< models of one surface with this one (derived_models.tsv)
};

/// Every triangle split into four at its edge midpoints (shared midpoints merged by the reader).
Surface subdivided(const Surface& s) {
  Surface out;
  out.vertices = s.vertices;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, added] = midpoint.emplace(key, static_cast<int>(out.vertices.size()));
    if (added) out.vertices.push_back(0.5 * (s.vertices[a] + s.vertices[b]));
    return it->second;
  };
  for (const Eigen::Vector3i& f : s.triangles) {
    const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    out.triangles.push_back({f[0], ab, ca});
    out.triangles.push_back({ab, f[1], bc});
    out.triangles.push_back({ca, bc, f[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

/// `a` with `b` (scaled to `scale` times a's diagonal) beside it.
Surface merged(const Surface& a, const Surface& b, double scale) {
  Surface out = a;
  const double da = bounding_box_diagonal(a), s = scale * da / bounding_box_diagonal(b);
  Eigen::Vector3d lo = b.vertices[0], a_hi = a.vertices[0];
  for (const auto& v : b.vertices) lo = lo.cwiseMin(v);
  for (const auto& v : a.vertices) a_hi = a_hi.cwiseMax(v);
  const Eigen::Vector3d shift = Eigen::Vector3d(a_hi.x() + 0.1 * da, 0, 0) - s * lo;
  const int offset = static_cast<int>(out.vertices.size());
  for (const auto& v : b.vertices) out.vertices.push_back(s * v + Eigen::Vector3d(shift.x(), 0, 0));
  for (const auto& f : b.triangles) out.triangles.push_back(f + Eigen::Vector3i::Constant(offset));
  return out;
}

/// How far `s` is from mirror-symmetric, over the diagonal: reflected in each plane through its
/// centroid normal to a principal axis, the 90th percentile of its vertices' distances to
/// itself, the least over the three planes.
double mirror_asymmetry(const Surface& s) {
  std::vector<Eigen::Vector3d> points;
  const std::size_t stride = std::max<std::size_t>(1, s.vertices.size() / 4000);
  for (std::size_t i = 0; i < s.vertices.size(); i += stride) points.push_back(s.vertices[i]);
  const PrincipalAxes principal = principal_axes(points);
  const fixtures::SurfaceDistance distance(s);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = principal.axes.col(k);
    std::vector<Eigen::Vector3d> reflected;
    for (const Eigen::Vector3d& p : points)
      reflected.push_back(p - 2 * (p - principal.mean).dot(e) * e);
    best = std::min(best, distance.quantile(reflected, 0.9));
  }
  return best / bounding_box_diagonal(s);
}

/// Four copies of `s` on a 2 x 2 grid, as a print plate holds them.
Surface plate(const Surface& s) {
  Surface out;
  const double step = 1.1 * bounding_box_diagonal(s);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d shift((k % 2) * step, (k / 2) * step, 0);
    const int offset = static_cast<int>(out.vertices.size());
    for (const auto& v : s.vertices) out.vertices.push_back(v + shift);
    for (const auto& f : s.triangles)
      out.triangles.push_back(f + Eigen::Vector3i::Constant(offset));
  }
  return out;
}

/// Writes the variants of model `family` (the next model's mesh `other` for the merge).
void write_variants(const Surface& mesh, const Surface& other, int family, int other_family,
                    const std::string& name, const std::filesystem::path& dir,
                    std::vector<File>& files) {
  const double diagonal = bounding_box_diagonal(mesh);
  auto add = [&](const std::string& kind, const Surface& s, const std::string& extension) {
    const std::string path = (dir / (name + "_" + kind + extension)).string();
    write_surface(s, path);
    files.push_back({path, kind, family, kind == "merged" ? other_family : -1, {}});
  };
  const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(family);
  const Eigen::Matrix4d motion = fixtures::random_rigid_motion(seed, diagonal).matrix();
  Eigen::Matrix4d mirror = fixtures::random_rigid_motion(seed + 1, diagonal).matrix();
  mirror.col(0) = -mirror.col(0);
  Eigen::Matrix4d inches = Eigen::Matrix4d::Identity(), metres = inches;
  inches.topLeftCorner<3, 3>() *= 25.4;
  metres.topLeftCorner<3, 3>() *= 0.001;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::Vector3d cut_direction =
      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  add("stl", mesh, ".stl");
  add("obj", mesh, ".obj");
  add("off", mesh, ".off");
  add("glb", mesh, ".glb");
  add("3mf", mesh, ".3mf");
  add("moved", fixtures::resaved(fixtures::mapped(mesh, motion), fixtures::SavedPrecision::Digits7),
      ".ply");
  add("inches", fixtures::mapped(mesh, inches), ".obj");
  add("metres", fixtures::mapped(mesh, metres), ".ply");
  add("decimated-50", fixtures::decimated(mesh, 0.5), ".ply");
  add("decimated-10", fixtures::decimated(mesh, 0.1), ".ply");
  add("subdivided", subdivided(mesh), ".ply");
  add("remeshed", bench::remeshed(mesh, 0.01 * diagonal), ".ply");
  add("mirrored", fixtures::mapped(mesh, mirror), ".ply");
  add("noisy-0.2", fixtures::with_noise(mesh, 0.002 * diagonal, seed), ".ply");
  add("noisy-0.5", fixtures::with_noise(mesh, 0.005 * diagonal, seed), ".ply");
  add("cut-70", fixtures::cropped(mesh, 0.7, cut_direction), ".ply");
  add("merged", merged(mesh, other, 0.6), ".ply");
  add("plate", plate(mesh), ".ply");
}

const std::vector<std::string> kKinds = {
    "stl",      "obj",       "off",          "glb",          "3mf",        "moved",
    "inches",   "metres",    "decimated-50", "decimated-10", "subdivided", "remeshed",
    "mirrored", "noisy-0.2", "noisy-0.5",    "cut-70",       "merged",     "plate"};
const std::set<std::string> kPartKinds = {"cut-70", "merged", "plate"};
constexpr double kPermissiveResemblance = 0.01, kPermissiveContainment = 0.2,
                 kPermissiveSurfaceShare = 0.5;

enum class Truth { Positive, Negative, Either };

Truth truth(const File& a, const File& b) {
  if (a.family == b.family) {
    if (a.kind == "original" || b.kind == "original") return Truth::Positive;
    return Truth::Either;
  }
  if (a.other_family == b.family || b.other_family == a.family) return Truth::Either;
  if (std::count(a.derived_families.begin(), a.derived_families.end(), b.family))
    return Truth::Either;
  return Truth::Negative;
}

std::string hex(const unsigned char* digest) {
  std::string out;
  char byte[3];
  for (int i = 0; i < SHA256_DIGEST_LENGTH; ++i)
    std::snprintf(byte, 3, "%02x", digest[i]), out += byte;
  return out;
}

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  return hex(digest);
}

/// The sorted vertex coordinates rounded to 10^-5 of the diagonal, hashed: what mesh libraries
/// use as a geometry identifier (independent of vertex order and file format, not of motion).
std::string vertex_hash(const Surface& s) {
  const double quantum = 1e-5 * bounding_box_diagonal(s);
  std::vector<std::array<long long, 3>> rounded;
  for (const auto& v : s.vertices)
    rounded.push_back({std::llround(v.x() / quantum), std::llround(v.y() / quantum),
                       std::llround(v.z() / quantum)});
  std::sort(rounded.begin(), rounded.end());
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(rounded.data()), rounded.size() * 24, digest);
  return hex(digest);
}

/// Osada et al.'s D2: the distances between 2^14 pairs of area-weighted random surface points,
/// over their mean (scale-invariant), in 64 bins on [0, 4).
std::vector<double> d2_histogram(const Surface& s) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& f : s.triangles) {
    total +=
        0.5 *
        (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  auto point = [&] {
    const std::size_t t =
        std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin();
    const Eigen::Vector3i& f = s.triangles[std::min(t, s.triangles.size() - 1)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    return Eigen::Vector3d(s.vertices[f[0]] + a * (s.vertices[f[1]] - s.vertices[f[0]]) +
                           b * (s.vertices[f[2]] - s.vertices[f[0]]));
  };
  std::vector<double> d(1 << 14);
  double mean = 0;
  for (double& x : d) mean += x = (point() - point()).norm();
  mean /= static_cast<double>(d.size());
  std::vector<double> bins(64, 0.0);
  for (double x : d) bins[std::min(63, static_cast<int>(16 * x / mean))] += 1.0 / d.size();
  return bins;
}

double l1(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
  return s;
}

using PairSet = std::set<std::pair<int, int>>;

struct Score {
  int tp = 0, fp = 0, positives = 0;
  std::map<std::string, std::pair<int, int>> per_kind;  // found, of
  double precision() const { return tp + fp ? static_cast<double>(tp) / (tp + fp) : 1.0; }
  double recall() const { return positives ? static_cast<double>(tp) / positives : 0.0; }
  double f1() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0;
  }
};

Score score(const std::vector<File>& files, const PairSet& found) {
  Score s;
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j) {
      const Truth t = truth(files[i], files[j]);
      const bool hit = found.count({static_cast<int>(i), static_cast<int>(j)}) > 0;
      if (t == Truth::Positive) {
        ++s.positives;
        s.tp += hit;
        const std::string& kind = files[i].kind == "original" ? files[j].kind : files[i].kind;
        auto& [n_found, n_of] = s.per_kind[kind];
        n_found += hit;
        ++n_of;
      } else if (t == Truth::Negative) {
        s.fp += hit;
      }
    }
  return s;
}

/// Pairs whose score passes `keep`, over all pairs (the peers compare every pair).
template <typename Keep>
PairSet all_pairs(std::size_t n, const Keep& keep) {
  PairSet out;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (keep(i, j)) out.emplace(static_cast<int>(i), static_cast<int>(j));
  return out;
}

/// The threshold of `value(i, j)` (kept when >= threshold, or <= with `below`) best by F1 over
/// `candidates`.
template <typename Value>
double best_threshold(const std::vector<File>& files, const Value& value, bool below,
                      const std::vector<double>& candidates) {
  double best = candidates.front(), best_f1 = -1;
  for (double t : candidates) {
    const double f1 = score(files, all_pairs(files.size(),
                                             [&](std::size_t i, std::size_t j) {
                                               const double v = value(i, j);
                                               return below ? v <= t : v >= t;
                                             }))
                          .f1();
    if (f1 > best_f1) best_f1 = f1, best = t;
  }
  return best;
}

struct Half {
  std::vector<File> files;
  std::vector<std::string> sha, vertex;
  std::vector<std::vector<double>> d2;
  std::vector<Fingerprint> whole;
  Duplicates found;
  double job_seconds = 0;
};

/// bench/derived_models.tsv: pairs of mesh names that are one surface.
std::vector<std::pair<std::string, std::string>> read_derived(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read the list of derived models");
  std::vector<std::pair<std::string, std::string>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t'), second = line.find('\t', tab + 1);
    if (tab == std::string::npos || second == std::string::npos)
      throw std::runtime_error(file + ": a line without three fields: " + line);
    out.emplace_back(line.substr(0, tab), line.substr(tab + 1, second - tab - 1));
  }
  return out;
}

Half build_half(const std::vector<bench::SetEntry>& entries,
                const std::vector<std::pair<std::string, std::string>>& derived,
                const std::string& data, const std::string& cgal,
                const std::filesystem::path& dir) {
  Half h;
  std::vector<Surface> meshes;
  for (const auto& e : entries) meshes.push_back(read_surface(e.file(data, cgal)));
  for (std::size_t k = 0; k < entries.size(); ++k) {
    h.files.push_back({entries[k].file(data, cgal), "original", static_cast<int>(k), -1, {}});
    const std::size_t other = (k + 1) % entries.size();
    write_variants(meshes[k], meshes[other], static_cast<int>(k), static_cast<int>(other),
                   entries[k].name(), dir, h.files);
  }
  std::map<std::string, int> family_of;
  for (std::size_t k = 0; k < entries.size(); ++k)
    family_of[entries[k].name()] = static_cast<int>(k);
  for (const auto& [x, y] : derived) {
    if (!family_of.count(x) || !family_of.count(y)) continue;  // in different halves
    const int fx = family_of[x], fy = family_of[y];
    for (File& f : h.files)
      if (f.family == fx)
        f.derived_families.push_back(fy);
      else if (f.family == fy)
        f.derived_families.push_back(fx);
  }
  std::vector<std::string> paths;
  for (const File& f : h.files) paths.push_back(f.path);
  const auto start = std::chrono::steady_clock::now();
  // Permissive thresholds, so that every pair's evidence is kept and the thresholds of
  // `duplicates` can be chosen on the development half afterwards (dup_pairs).
  DuplicateOptions options;
  options.show_progress = true;
  options.min_resemblance = kPermissiveResemblance;
  options.min_containment = kPermissiveContainment;
  options.min_surface_share = kPermissiveSurfaceShare;
  h.found = find_duplicates(paths, options);
  h.job_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ParameterRequest request;
  const FingerprintParams whole = resolve_parameters(request, 1.0);
  h.sha.resize(paths.size());
  h.vertex.resize(paths.size());
  h.d2.resize(paths.size());
  h.whole.resize(paths.size());
  tbb::parallel_for(std::size_t{0}, paths.size(), [&](std::size_t i) {
    const Surface s = read_surface(paths[i]);
    h.sha[i] = file_sha256(paths[i]);
    h.vertex[i] = vertex_hash(s);
    h.d2[i] = d2_histogram(s);
    h.whole[i] = fingerprint_surface(normalized(s, Normalization::Diagonal), whole);
  });
  return h;
}

struct Thresholds {
  double d2 = 0, resemblance = 0;
  double dup_resemblance = 0, dup_containment = 0;  ///< of `duplicates`: verified values
  double surface_share = 0;  ///< DuplicateOptions::min_surface_share, at the other defaults
  /// DuplicateOptions::part_size_ratio (0: a pair resembling as a variant is never a part)
  double part_size_ratio = DuplicateOptions{}.part_size_ratio;
};

/// The pairs `duplicates` relates at verified resemblance >= `min_r` or verified containment >=
/// `min_c` (over its permissive run); with `parts`, `mirrored` and `others_as_part`, how many
/// positive part kinds it relates as parts, by model whether it flags the mirrored copy it finds,
/// and how many positive pairs of the other kinds (copies and variants) it calls parts.
/// With `surface_share` the surface check counts too (DuplicateOptions::min_surface_share); its
/// comparisons were made for the pairs the library's defaults compare.
PairSet dup_pairs(const Half& h, double min_r, double min_c, double part_size_ratio,
                  std::optional<double> surface_share, int* parts = nullptr,
                  std::map<int, bool>* mirrored = nullptr, int* others_as_part = nullptr) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < h.files.size(); ++i) index[h.files[i].path] = static_cast<int>(i);
  // The library's rule at these thresholds (a pair found through a piece has verified 0).
  DuplicateOptions rule;
  rule.min_resemblance = min_r;
  rule.copy_resemblance = 1;
  rule.min_containment = min_c;
  rule.part_size_ratio = part_size_ratio;
  rule.surface_check = surface_share.has_value();
  rule.min_surface_share = surface_share.value_or(1.0);
  PairSet found;
  for (const DuplicatePair& p : h.found.pairs) {
    const std::optional<Relation> relation = relation_at(p, rule);
    if (!relation) continue;
    const bool part = relation == Relation::Part;
    int a = index.at(h.found.paths[p.a]), b = index.at(h.found.paths[p.b]);
    if (a > b) std::swap(a, b);
    found.emplace(a, b);
    const File &fa = h.files[a], &fb = h.files[b];
    if (truth(fa, fb) != Truth::Positive) continue;
    const std::string& kind = fa.kind == "original" ? fb.kind : fa.kind;
    if (parts && kPartKinds.count(kind)) *parts += part;
    if (others_as_part && !kPartKinds.count(kind)) *others_as_part += part;
    if (mirrored && kind == "mirrored") (*mirrored)[fa.family] = p.mirrored;
  }
  return found;
}

/// The thresholds of `duplicates` with the highest recall at precision >= 0.99 on `h` (the
/// issue's target), else the highest F1.
std::pair<double, double> choose_dup_thresholds(const Half& h, double part_size_ratio) {
  std::pair<double, double> best{0.2, 0.5};
  double best_recall = -1, best_f1 = -1;
  bool met = false;
  std::vector<double> resemblances = {0.01, 0.015, 0.02, 0.025, 0.03, 0.04};
  for (double r = 0.05; r <= 0.501; r += 0.025) resemblances.push_back(r);
  for (double r : resemblances)
    for (double c = 0.2; c <= 0.951; c += 0.05) {
      const Score s = score(h.files, dup_pairs(h, r, c, part_size_ratio, std::nullopt));
      const bool ok = s.precision() >= 0.99;
      if ((ok && (!met || s.recall() > best_recall)) || (!ok && !met && s.f1() > best_f1)) {
        best = {r, c};
        best_recall = s.recall();
        best_f1 = s.f1();
        met = met || ok;
      }
    }
  return best;
}

/// The surface share with the highest recall at precision >= 0.99 on `h` at the library's other
/// defaults, over 0.50-0.99, else the highest F1.
double choose_surface_share(const Half& h, double part_size_ratio) {
  const DuplicateOptions defaults;
  double best = 0.99, best_recall = -1, best_f1 = -1;
  bool met = false;
  for (int k = 50; k <= 99; ++k) {
    const double share = 0.01 * k;
    const Score s = score(h.files, dup_pairs(h, defaults.min_resemblance, defaults.min_containment,
                                             part_size_ratio, share));
    const bool ok = s.precision() >= 0.99;
    if ((ok && (!met || s.recall() > best_recall)) || (!ok && !met && s.f1() > best_f1)) {
      best = share;
      best_recall = s.recall();
      best_f1 = s.f1();
      met = met || ok;
    }
  }
  return best;
}

void report(const std::string& title, const Half& h, const Thresholds& t) {
  const std::size_t n = h.files.size();
  std::map<std::string, Score> methods;
  methods["sha256"] =
      score(h.files, all_pairs(n, [&](auto i, auto j) { return h.sha[i] == h.sha[j]; }));
  methods["vertex hash"] =
      score(h.files, all_pairs(n, [&](auto i, auto j) { return h.vertex[i] == h.vertex[j]; }));
  methods["D2"] =
      score(h.files, all_pairs(n, [&](auto i, auto j) { return l1(h.d2[i], h.d2[j]) <= t.d2; }));
  methods["resemblance"] =
      score(h.files, all_pairs(n, [&](auto i, auto j) {
              return estimate_resemblance(h.whole[i], h.whole[j]).resemblance >= t.resemblance;
            }));
  int parts_of = 0, mirrored_of = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (h.files[i].kind != "original") {
      parts_of += kPartKinds.count(h.files[i].kind) > 0;
      mirrored_of += h.files[i].kind == "mirrored";
    }
  // Whether each model is mirror-symmetric (its mirror image is then a moved copy, and
  // "mirrored" cannot be told): within 1 % of the diagonal, delta, the fingerprints' resolution.
  std::map<int, bool> asymmetric;
  for (const File& f : h.files)
    if (f.kind == "original") asymmetric[f.family] = mirror_asymmetry(read_surface(f.path)) > 0.01;
  const int asymmetric_models = static_cast<int>(
      std::count_if(asymmetric.begin(), asymmetric.end(), [](const auto& a) { return a.second; }));
  // Parts related as parts and mirrored copies flagged at `duplicates`' thresholds r and c (and
  // the surface check at `share`).
  auto relations = [&](double r, double c, std::optional<double> share) {
    int parts = 0, mirrored = 0, asymmetric_flagged = 0, others_as_part = 0;
    std::map<int, bool> flagged;
    const PairSet found =
        dup_pairs(h, r, c, t.part_size_ratio, share, &parts, &flagged, &others_as_part);
    for (const auto& [family, flag] : flagged) {
      mirrored += flag;
      asymmetric_flagged += flag && asymmetric.at(family);
    }
    char line[300];
    std::snprintf(line, sizeof line,
                  "parts (cut-70, merged, plate) related as part %d / %d; copies and variants of "
                  "the other kinds related as part %d; mirrored copies flagged %d / %d (of models "
                  "that are not mirror-symmetric within 1 %% of the diagonal: %d / %d)",
                  parts, parts_of, others_as_part, mirrored, mirrored_of, asymmetric_flagged,
                  asymmetric_models);
    return std::pair{found, std::string(line)};
  };
  const DuplicateOptions defaults;
  const double r0 = defaults.min_resemblance, c0 = defaults.min_containment;
  auto verified_text = [](double r, double c) {
    return "verified >= " + std::to_string(r).substr(0, 5) +
           ", containment >= " + std::to_string(c).substr(0, 4);
  };
  struct Row {
    std::string name, threshold;
  };
  std::vector<Row> rows = {{"sha256", "equal"},
                           {"vertex hash", "equal"},
                           {"D2", "L1 <= " + std::to_string(t.d2).substr(0, 5)},
                           {"resemblance", ">= " + std::to_string(t.resemblance).substr(0, 5)}};
  const auto [found, chosen_relations] = relations(t.dup_resemblance, t.dup_containment, {});
  methods["duplicates"] = score(h.files, found);
  rows.push_back({"duplicates", verified_text(t.dup_resemblance, t.dup_containment)});
  methods["without the surface check"] = score(h.files, relations(r0, c0, {}).first);
  rows.push_back({"without the surface check", verified_text(r0, c0)});
  methods["surface share chosen on development"] =
      score(h.files, relations(r0, c0, t.surface_share).first);
  rows.push_back({"surface share chosen on development",
                  verified_text(r0, c0) +
                      ", surface share >= " + std::to_string(t.surface_share).substr(0, 4)});
  const auto [found_at_defaults, default_relations] = relations(r0, c0, defaults.min_surface_share);
  methods["duplicates at the library's defaults"] = score(h.files, found_at_defaults);
  rows.push_back({"duplicates at the library's defaults",
                  verified_text(r0, c0) + ", surface share >= " +
                      std::to_string(defaults.min_surface_share).substr(0, 4)});

  std::printf("\n## %s: %zu files (%zu models)\n\n", title.c_str(), n, n / (kKinds.size() + 1));
  std::printf(
      "| method | threshold | precision | recall | recall without decimated-10 "
      "|\n|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    const Score& s = methods[row.name];
    int found10 = 0, of10 = 0;
    for (const auto& [kind, counts] : s.per_kind)
      if (kind != "decimated-10") found10 += counts.first, of10 += counts.second;
    std::printf("| %s | %s | %.3f | %.3f | %.3f |\n", row.name.c_str(), row.threshold.c_str(),
                s.precision(), s.recall(), of10 ? static_cast<double>(found10) / of10 : 0.0);
  }
  std::printf("\n| kind |");
  for (const Row& row : rows) std::printf(" %s |", row.name.c_str());
  std::printf("\n|---|");
  for (std::size_t k = 0; k < rows.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (const std::string& kind : kKinds) {
    std::printf("| %s |", kind.c_str());
    for (const Row& row : rows) {
      const auto& c = methods[row.name].per_kind[kind];
      std::printf(" %d / %d |", c.first, c.second);
    }
    std::printf("\n");
  }
  std::printf(
      "\nduplicates: %s; at the library's defaults: %s; %zu candidate pairs of %zu; whole job "
      "(reading, 3 fingerprints a file and one per piece, joining) %.1f s = %.1f files/s\n",
      chosen_relations.c_str(), default_relations.c_str(), h.found.candidate_pairs, n * (n - 1) / 2,
      h.job_seconds, n / h.job_seconds);
}

int bench_main(int argc, char** argv) {
  CLI::App app("the variant test bed of shapeprint duplicates, side by side with its peers");
  std::string half = "both", cgal, keep,
              list = std::string(SHAPEPRINT_SOURCE_DIR) + "/bench/alignment_testbed.tsv";
  std::vector<std::string> only;
  Thresholds chosen;
  app.add_option("--half", half, "dev, val or both")->check(CLI::IsMember({"dev", "val", "both"}));
  app.add_option("--sets", list, "the list of meshes (half, scanner, source, path)");
  app.add_option("--cgal", cgal, "libcgal-demo's data folder; default $SHAPEPRINT_CGAL_DATA");
  app.add_option("--only", only, "only these mesh names");
  app.add_option("--keep", keep, "write the variants here (kept) instead of a temporary folder");
  app.add_option("--part-size-ratio", chosen.part_size_ratio,
                 "relate as parts at this size ratio (DuplicateOptions::part_size_ratio; 0: "
                 "the rule before it)")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing (SHAPEPRINT_DATA)\n"), 1;
  if (cgal.empty() && std::getenv("SHAPEPRINT_CGAL_DATA"))
    cgal = std::getenv("SHAPEPRINT_CGAL_DATA");
  const std::vector<bench::SetEntry> sets = bench::read_sets(list);
  const auto derived =
      read_derived(std::string(SHAPEPRINT_SOURCE_DIR) + "/bench/derived_models.tsv");
  fixtures::ScratchDir scratch("shapeprint-duplicates");
  bool have_thresholds = false;
  for (const std::string h : {"dev", "val"}) {
    std::vector<bench::SetEntry> entries;
    for (const auto& e : sets)
      if (e.half == h &&
          (only.empty() || std::find(only.begin(), only.end(), e.name()) != only.end())) {
        if (e.source == "cgal" && cgal.empty())
          throw std::runtime_error(e.path + " needs --cgal (libcgal-demo's data)");
        entries.push_back(e);
      }
    // The peers' thresholds are chosen on the development half, so it is built even for --half
    // val.
    if (entries.empty()) {
      if (h == "dev")
        throw std::runtime_error(
            "thresholds are chosen on the development half: --only needs one "
            "of its meshes");
      continue;
    }
    const std::filesystem::path dir =
        (keep.empty() ? scratch.path() : std::filesystem::path(keep)) / h;
    std::filesystem::create_directories(dir);
    const Half built = build_half(entries, derived, data, cgal, dir);
    if (!have_thresholds) {
      std::vector<double> d2_candidates, r_candidates;
      for (int k = 1; k <= 100; ++k) d2_candidates.push_back(0.01 * k);
      for (int k = 1; k <= 99; ++k) r_candidates.push_back(0.01 * k);
      chosen.d2 = best_threshold(
          built.files, [&](auto i, auto j) { return l1(built.d2[i], built.d2[j]); }, true,
          d2_candidates);
      chosen.resemblance = best_threshold(
          built.files,
          [&](auto i, auto j) {
            return estimate_resemblance(built.whole[i], built.whole[j]).resemblance;
          },
          false, r_candidates);
      std::tie(chosen.dup_resemblance, chosen.dup_containment) =
          choose_dup_thresholds(built, chosen.part_size_ratio);
      chosen.surface_share = choose_surface_share(built, chosen.part_size_ratio);
      have_thresholds = true;
    }
    if (half == "both" || half == h)
      report(h == "dev" ? "Development half" : "Validation half", built, chosen);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::report_errors("duplicates", [&] { return bench_main(argc, argv); });
}
