// The alignment test bed (issue 29): virtual scan sets of the meshes listed in
// bench/alignment_testbed.tsv (the shared meshes and libcgal-demo's), split once into a
// development and a validation half, and the real bunny scans. Each set is aligned as
// `shapeprint align` aligns it (align_scan_set); per set it prints the components, the scans
// placed wrongly, the registrations against the budget, and the ROC AUC as a ranking of
// overlapping pairs (>= 0.3) above disjoint ones (< 0.05) of `matrix --score verified`, of the
// plain resemblance, of the alignment's own overlaps (0 across components), of those within a
// component and the verified score across, and with --registered of `matrix --score
// registered` and `matrix --score evidence`. Each half ends with its totals.
//
// A scan counts as placed wrongly when, carried into the mesh's frame through its component,
// the 90th percentile of its points' distances to the mesh exceeds 0.5 % of the diagonal. A
// component is carried by the member that places most of the others right, so a pose that is
// right up to a symmetry of the object counts as right.
//
//   build/bench/alignment_testbed [--half dev|val|both] [--only NAME...] [--cgal DIR]
//                                 [--no-repeat] [--no-auc] [--no-bunny] [--verbose]
//                                 [--sampler NAME] [--registered] [--forget-refusals]
//                                 [--scores-only] [--motions]
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "report_errors.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/align_scan_set.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/compare_matrix.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/sampling/sample_surface.h"
#include "shapeprint/util/statistics.h"
#include "test_support.h"
#include "testbed_meshes.h"
#include "virtual_scanner.h"

namespace fs = std::filesystem;
using namespace shapeprint;
using shapeprint::bench::read_sets;
using shapeprint::bench::SetEntry;

namespace {

using Clock = std::chrono::steady_clock;

/// The scanner settings of the test bed: the tests' scanner, the finer and quieter one,
/// and a sparse, noisy one with fewer views (60 degrees apart) from higher up.
fixtures::VirtualScannerOptions scanner(const std::string& name) {
  fixtures::VirtualScannerOptions o;
  if (name == "standard") return o;
  if (name == "fine") return fixtures::fine_scanner();
  if (name == "sparse") {
    o.views_around = 6;
    o.elevation_deg = 30;
    o.views_above = 1;
    o.resolution = 200;
    o.noise = 0.001;
    return o;
  }
  throw std::runtime_error("unknown scanner setting '" + name + "'");
}

/// A set of scans of one object with their true poses (scanner frame -> the mesh's frame).
struct ScanSet {
  std::string name, half, scanner;
  Surface mesh;
  std::vector<Surface> scans;
  std::vector<Eigen::Isometry3d> truth;
};

/// Every `stride`-th point, about 2000 in all.
std::vector<Eigen::Vector3d> thinned(const std::vector<Eigen::Vector3d>& points) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 2000);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

/// Scans placed wrongly in `a` (see the file comment).
int wrongly_placed(const ScanSet& set, const ScanAlignment& a, const fixtures::SurfaceDistance& d,
                   double limit, std::vector<int>* wrong_scans) {
  int wrong = 0;
  for (const auto& c : a.components) {
    if (c.size() < 2) continue;
    std::vector<int> best;
    for (int anchor : c) {
      std::vector<int> off;
      const Eigen::Matrix4d to_world = set.truth[anchor].matrix() * a.to_common[anchor].inverse();
      for (int i : c) {
        if (i == anchor) continue;
        const auto points = transformed(thinned(set.scans[i].vertices), to_world * a.to_common[i]);
        if (d.quantile(points, 0.9) > limit) off.push_back(i);
      }
      if (anchor == c.front() || off.size() < best.size()) best = off;
    }
    wrong += static_cast<int>(best.size());
    if (wrong_scans) wrong_scans->insert(wrong_scans->end(), best.begin(), best.end());
  }
  return wrong;
}

/// How often the verified overlap's motion is right, by its score: pairs with a score in
/// [kScoreEdges[k], kScoreEdges[k + 1]), and of those the ones whose motion puts the first scan
/// roughly on the mesh (the 90th percentile of its distances within 2 % of the diagonal: the
/// motion comes from shingle centres, not a registration, and right ones measure 0.2-0.7 %) —
/// what a pose shown beside a score is worth.
constexpr std::array<double, 8> kScoreEdges = {0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.01};
struct MotionBins {
  std::array<int, kScoreEdges.size() - 1> pairs{}, right{};
  void add(const MotionBins& o) {
    for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k] += o.pairs[k], right[k] += o.right[k];
  }
};

struct Aucs {
  double verified = NAN, resemblance = NAN, aligned = NAN, combined = NAN, registered = NAN,
         evidence = NAN;
  std::size_t positives = 0, negatives = 0;
  MotionBins motions;  ///< with --motions
};

/// What `matrix --score verified`, `matrix`, the alignment (`overlaps` of alignment.json, the
/// smaller of the two shares) and `overlap_evidence` of alignment.json say of every pair, against
/// the true overlap (the smaller share of either scan within 0.5 % of the diagonal of the other,
/// in the true poses). With `registered`, also every pair registered as `overlap` registers two
/// shapes. Without `found` (--scores-only) the alignment's columns are nan.
Aucs pair_aucs(const ScanSet& set, std::optional<Sampler> sampler, const ScanSetAlignment* found,
               bool registered, bool motions) {
  BatchOptions options;  // matrix's defaults: the scan preset for single-view clouds
  options.request.sampler = sampler;
  const BatchParameters parameters = resolve_batch(set.scans, options);
  std::vector<std::vector<Fingerprint>> fps =
      fingerprint_surfaces(set.scans, parameters.scales, options.limits, false);
  const auto verified = compare_matrix(fps, MatrixScore::Verified);
  const auto resemblance = compare_matrix(fps, MatrixScore::Resemblance);
  std::vector<std::vector<Eigen::Vector3d>> world;
  for (std::size_t i = 0; i < set.scans.size(); ++i)
    world.push_back(transformed(set.scans[i].vertices, set.truth[i].matrix()));
  const double radius = 0.005 * bounding_box_diagonal(set.mesh);
  const std::size_t n = set.scans.size();
  RegisteredMatrices registration{std::vector<std::vector<double>>(n, std::vector<double>(n, NAN)),
                                  std::vector<std::vector<double>>(n, std::vector<double>(n, NAN))};
  if (registered) {
    std::vector<Fingerprint> single;
    for (const auto& f : fps) single.push_back(f[0]);
    registration = registered_matrix(single, set.scans);  // matrix --score registered / evidence
  }
  const std::vector<std::vector<double>> evidence =
      found ? overlap_evidence(*found)
            : std::vector<std::vector<double>>(n, std::vector<double>(n, NAN));
  std::vector<double> vp, vn, rp, rn, ap, an, cp, cn, gp, gn, ep, en;
  for (std::size_t i = 0; i < world.size(); ++i)
    for (std::size_t j = i + 1; j < world.size(); ++j) {
      const double o = std::min(fixtures::overlap_fraction(world[i], world[j], radius),
                                fixtures::overlap_fraction(world[j], world[i], radius));
      const double aligned =
          found ? std::min(found->alignment.overlaps[i][j], found->alignment.overlaps[j][i]) : NAN;
      const double combined = evidence[i][j];
      if (o >= 0.3)
        vp.push_back(verified[i][j]), rp.push_back(resemblance[i][j]), ap.push_back(aligned),
            cp.push_back(combined), gp.push_back(registration.fitness[i][j]),
            ep.push_back(registration.evidence[i][j]);
      if (o < 0.05)
        vn.push_back(verified[i][j]), rn.push_back(resemblance[i][j]), an.push_back(aligned),
            cn.push_back(combined), gn.push_back(registration.fitness[i][j]),
            en.push_back(registration.evidence[i][j]);
    }
  MotionBins bins;
  if (motions) {
    const fixtures::SurfaceDistance distance(set.mesh);
    const double limit = 0.02 * bounding_box_diagonal(set.mesh);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const SurfaceOverlap v = verified_surface_overlap(fps[i][0], fps[j][0]);
        const auto bin = std::upper_bound(kScoreEdges.begin(), kScoreEdges.end(), v.overlap) -
                         kScoreEdges.begin() - 1;
        const Eigen::Matrix4d pose = set.truth[j].matrix() * v.a_to_b;
        ++bins.pairs[bin];
        bins.right[bin] +=
            distance.quantile(transformed(thinned(set.scans[i].vertices), pose), 0.9) <= limit;
      }
  }
  return {roc_auc(vp, vn),
          roc_auc(rp, rn),
          found ? roc_auc(ap, an) : NAN,
          found ? roc_auc(cp, cn) : NAN,
          registered ? roc_auc(gp, gn) : NAN,
          registered ? roc_auc(ep, en) : NAN,
          vp.size(),
          vn.size(),
          bins};
}

ScanSet virtual_set(const SetEntry& e, const std::string& data, const std::string& cgal) {
  ScanSet set;
  set.name = e.name();
  set.half = e.half;
  set.scanner = e.scanner;
  set.mesh = read_surface(e.file(data, cgal));
  const fs::path dir =
      fs::temp_directory_path() / ("shapeprint-testbed-" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const auto& v : fixtures::virtual_scans(set.mesh, scanner(e.scanner))) {
    if (v.scan.vertices.size() < kMinAlignmentPoints) continue;  // a view that saw (almost) nothing
    // Written and read back as a user's scans would be, the scanner at the origin.
    const std::string path = (dir / (v.name + ".ply")).string();
    write_surface(v.scan, path);
    ReadOptions at_origin;
    at_origin.viewpoint = Eigen::Vector3d::Zero();
    set.scans.push_back(read_surface(path, at_origin));
    set.truth.push_back(v.to_world);
  }
  fs::remove_all(dir);
  return set;
}

ScanSet bunny_set(const std::string& data) {
  ScanSet set;
  set.name = "bunny (real scans)";
  set.half = "bunny";
  set.scanner = "Cyberware";
  set.mesh = read_surface(data + "/bunny/reconstruction/bun_zipper.ply");
  for (auto& s : fixtures::bunny_scans(data)) {
    set.scans.push_back(std::move(s.scan));
    set.truth.push_back(s.to_world);
  }
  return set;
}

struct Totals {
  int sets = 0, joined = 0, wrong = 0, sets_with_wrong = 0, over_budget = 0, repeats = 0;
  bool repeat_checked = false;
  double auc_verified = 0, auc_resemblance = 0, auc_aligned = 0, auc_combined = 0,
         auc_registered = 0, auc_evidence = 0;
  int aucs = 0;
  MotionBins motions;
  /// Sets without both kinds of pairs (nan) are left out of the means.
  void add(const Aucs& auc) {
    motions.add(auc.motions);
    if (!std::isfinite(auc.verified)) return;
    auc_verified += auc.verified, auc_resemblance += auc.resemblance, auc_aligned += auc.aligned,
        auc_combined += auc.combined, auc_registered += auc.registered,
        auc_evidence += auc.evidence, ++aucs;
  }
};

struct Flags {
  bool repeat = true, auc = true, verbose = false, registered = false, scores_only = false,
       motions = false;
  AlignmentOptions alignment;      ///< `align`'s defaults unless flags change them
  std::optional<Sampler> sampler;  ///< of the fingerprints (--sampler); unset: the presets'
};

void run_set(const ScanSet& set, const Flags& flags, Totals& t) {
  const fixtures::SurfaceDistance distance(set.mesh);
  const double limit = 0.005 * bounding_box_diagonal(set.mesh);
  const double voxel = default_voxel_size(set.scans);  // align_scan_set's default
  // --verbose: each registration, and whether its pose puts the source on the surface (the
  // frame of a group is that of its first member).
  auto on_attempt = [&](const RegistrationAttempt& t) {
    const int s = t.source_scan >= 0 ? t.source_scan : t.source_scans[0];
    const int g = t.source_scan >= 0 ? t.target_scan : t.target_scans[0];
    const Eigen::Matrix4d pose = set.truth[g].matrix() * t.result.source_to_target;
    const double p90 = distance.quantile(transformed(thinned(set.scans[s].vertices), pose), 0.9);
    std::fprintf(
        stderr,
        "  %zu onto %zu scans (%d onto %d): fitness %.3f rmse/voxel %.3f normals %.3f "
        "stability %.4f free-space %.3f %s %s%s%s confidence %.3f; rot-err %.1f deg, p90 %.2f %% "
        "of the diagonal: %s\n",
        t.source_scans.size(), t.target_scans.size(), s, g, t.result.fitness, t.result.rmse / voxel,
        t.result.normal_agreement, t.result.stability, t.result.free_space_violation,
        t.result.used_guess ? "guess" : "ransac", t.result.accepted ? "ACCEPTED" : "rejected",
        t.result.accepted ? "" : " for ", to_string(t.result.refusal), t.confidence,
        fixtures::rotation_degrees(set.truth[s].rotation().transpose() *
                                   pose.topLeftCorner<3, 3>()),
        100 * p90 / bounding_box_diagonal(set.mesh), p90 <= limit ? "right" : "WRONG");
  };
  if (flags.verbose) std::fprintf(stderr, "set %s (%s)\n", set.name.c_str(), set.scanner.c_str());
  const auto start = Clock::now();
  if (flags.scores_only) {
    const Aucs auc = pair_aucs(set, flags.sampler, nullptr, flags.registered, flags.motions);
    std::printf(
        "| %s | %s | %s | %zu | - | - | - | %.2f | %.2f | - | - | %.2f | %.2f | %zu/%zu | - | "
        "%.1f |\n",
        set.half.c_str(), set.scanner.c_str(), set.name.c_str(), set.scans.size(), auc.verified,
        auc.resemblance, auc.registered, auc.evidence, auc.positives, auc.negatives,
        std::chrono::duration<double>(Clock::now() - start).count());
    std::fflush(stdout);
    ++t.sets;
    t.add(auc);  // the alignment's columns stay nan
    return;
  }
  ScanSetOptions options;
  options.alignment = flags.alignment;
  options.batch.request.sampler = flags.sampler;
  const ScanSetAlignment result = align_scan_set(
      set.scans, options, false, {}, {},
      flags.verbose ? std::function<void(const RegistrationAttempt&)>(on_attempt) : nullptr);
  const ScanAlignment& a = result.alignment;
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  bool same = true;
  if (flags.repeat) {
    const ScanAlignment b = align_scan_set(set.scans, options).alignment;
    same = a.components == b.components && a.attempts.size() == b.attempts.size() &&
           a.to_common == b.to_common;
  }
  std::vector<int> wrong_scans;
  const int wrong = wrongly_placed(set, a, distance, limit, &wrong_scans);
  const int n = static_cast<int>(set.scans.size());
  const int budget = default_registration_budget(set.scans.size());
  const Aucs auc =
      flags.auc ? pair_aucs(set, flags.sampler, &result, flags.registered, flags.motions) : Aucs{};
  std::string wrong_list;
  for (int i : wrong_scans) wrong_list += (wrong_list.empty() ? "" : " ") + std::to_string(i);
  std::printf(
      "| %s | %s | %s | %d | %zu | %d%s | %zu (%d) | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | "
      "%zu/%zu | %s | %.1f |\n",
      set.half.c_str(), set.scanner.c_str(), set.name.c_str(), n, a.components.size(), wrong,
      wrong ? (" (" + wrong_list + ")").c_str() : "", a.attempts.size(), budget, auc.verified,
      auc.resemblance, auc.aligned, auc.combined, auc.registered, auc.evidence, auc.positives,
      auc.negatives, flags.repeat ? (same ? "yes" : "NO") : "-", seconds);
  std::fflush(stdout);
  ++t.sets;
  t.joined += a.components.size() == 1;
  t.wrong += wrong;
  t.sets_with_wrong += wrong > 0;
  t.over_budget += static_cast<int>(a.attempts.size()) > budget;
  t.repeats += flags.repeat && same;
  t.repeat_checked = flags.repeat;
  t.add(auc);
}

void print_header() {
  std::printf(
      "| half | scanner | set | scans | components | wrongly placed (scans) | registrations "
      "(budget) | AUC verified | AUC resemblance | AUC after align | AUC after align, "
      "else verified | AUC registered | AUC evidence | pairs >= 0.3 / < 0.05 | repeats | seconds "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void print_totals(const std::string& half, const Totals& t) {
  std::printf(
      "\n%s: %d sets; one component: %d (%.0f %%); wrongly placed scans: %d, in %d sets; over "
      "budget: %d; repeats: %s; mean AUC verified %.3f, resemblance %.3f, after align %.3f, after "
      "align else verified %.3f, registered %.3f, evidence %.3f (over %d sets)\n\n",
      half.c_str(), t.sets, t.joined, t.sets ? 100.0 * t.joined / t.sets : 0.0, t.wrong,
      t.sets_with_wrong, t.over_budget,
      t.repeat_checked ? (std::to_string(t.repeats) + " of " + std::to_string(t.sets)).c_str()
                       : "not checked",
      t.aucs ? t.auc_verified / t.aucs : NAN, t.aucs ? t.auc_resemblance / t.aucs : NAN,
      t.aucs ? t.auc_aligned / t.aucs : NAN, t.aucs ? t.auc_combined / t.aucs : NAN,
      t.aucs ? t.auc_registered / t.aucs : NAN, t.aucs ? t.auc_evidence / t.aucs : NAN, t.aucs);
  if (std::accumulate(t.motions.pairs.begin(), t.motions.pairs.end(), 0) > 0) {
    std::printf("| %s: verified overlap | pairs | its motion right |\n|---|---|---|\n",
                half.c_str());
    for (std::size_t k = 0; k < t.motions.pairs.size(); ++k)
      std::printf("| %.2f-%.2f | %d | %d (%.0f %%) |\n", kScoreEdges[k],
                  std::min(1.0, kScoreEdges[k + 1]), t.motions.pairs[k], t.motions.right[k],
                  t.motions.pairs[k] ? 100.0 * t.motions.right[k] / t.motions.pairs[k] : NAN);
    std::printf("\n");
  }
  std::fflush(stdout);
}

int bench_main(int argc, char** argv) {
  CLI::App app("alignment test bed: development and validation halves, and the bunny");
  std::string half = "both",
              list = std::string(SHAPEPRINT_SOURCE_DIR) + "/bench/alignment_testbed.tsv";
  std::string cgal;
  std::vector<std::string> only;
  Flags flags;
  bool no_bunny = false;
  app.add_option("--half", half, "dev, val or both")->check(CLI::IsMember({"dev", "val", "both"}));
  app.add_option("--sets", list, "the list of sets (half, scanner, source, path)");
  app.add_option("--cgal", cgal,
                 "libcgal-demo's data folder extracted (holding data/meshes); default "
                 "$SHAPEPRINT_CGAL_DATA");
  app.add_option("--only", only, "only the sets of these mesh names");
  app.add_flag("!--no-repeat", flags.repeat, "do not align each set twice to check it repeats");
  app.add_flag("!--no-auc", flags.auc, "skip the pairwise verified scores");
  app.add_flag("--scores-only", flags.scores_only,
               "no alignment: only the fingerprints' scores (and --registered) of every pair");
  app.add_flag("--registered", flags.registered,
               "also register every pair as overlap does (slow): columns AUC registered and "
               "AUC evidence (matrix --score registered / evidence)");
  app.add_flag("--no-bunny", no_bunny, "skip the real bunny scans");
  app.add_flag("--motions", flags.motions,
               "also tell, by verified overlap, how often its motion puts the scan on the mesh");
  app.add_flag("--verbose", flags.verbose,
               "every registration, with its rotation error and whether its pose is right");
  std::string sampler;
  app.add_option("--sampler", sampler,
                 "sampler of the fingerprints (repulsion, hard-core); default: the presets'");
  app.add_flag("!--forget-refusals", flags.alignment.remember_refusals,
               "accept joins of scans refused before for a misfit");
  app.add_option("--ambiguity-ratio", flags.alignment.registration.ambiguity_ratio,
                 "RegistrationOptions::ambiguity_ratio (0: no ambiguity test)");
  CLI11_PARSE(app, argc, argv);
  if (!sampler.empty()) flags.sampler = sampler_from_string(sampler);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing (SHAPEPRINT_DATA)\n"), 1;
  if (cgal.empty() && std::getenv("SHAPEPRINT_CGAL_DATA"))
    cgal = std::getenv("SHAPEPRINT_CGAL_DATA");
  const std::vector<SetEntry> sets = read_sets(list);
  for (const std::string h : {"dev", "val"}) {
    if (half != "both" && half != h) continue;
    std::printf("## %s half\n\n", h == "dev" ? "Development" : "Validation");
    print_header();
    Totals totals;
    for (const SetEntry& e : sets) {
      if (e.half != h) continue;
      if (!only.empty() && std::find(only.begin(), only.end(), e.name()) == only.end()) continue;
      if (e.source == "cgal" && cgal.empty())
        throw std::runtime_error("set " + e.path + " needs --cgal (libcgal-demo's data)");
      run_set(virtual_set(e, data, cgal), flags, totals);
    }
    print_totals(h, totals);
  }
  if (!no_bunny && only.empty()) {
    std::printf("## Real scans\n\n");
    print_header();
    Totals totals;
    run_set(bunny_set(data), flags, totals);
    print_totals("bunny", totals);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
