// Invariance at file precision (issue 33): each mesh of bench/alignment_testbed.tsv (development
// and validation halves) is moved by seeded rigid motions, reordered and "re-saved" at 6 or 7
// significant digits or as float32, and fingerprinted again with the original's parameters. Per
// mesh it prints the lowest resemblance to the original at each precision, at the whole-shape
// defaults and with the fragile preset, and for a smooth bump of 2 % of the diagonal over 10 % of
// the area: the fragile resemblance, the share of the bumped vertices flagged (changed or not
// covered) and of the untouched ones reported unchanged.
//
//   build/bench/invariance [--half dev|val|both] [--only NAME...] [--motions N] [--cgal DIR]
//                          [--whole-repulsion N] [--fragile-repulsion N] [--sampler NAME]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "report_errors.h"
#include "shapeprint/applications/authenticate.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/sampling/sample_surface.h"
#include "test_support.h"
#include "testbed_meshes.h"

using namespace shapeprint;
using fixtures::SavedPrecision;

namespace {

constexpr SavedPrecision kPrecisions[] = {SavedPrecision::Digits6, SavedPrecision::Digits7,
                                          SavedPrecision::Float32};

FingerprintParams params_for(const Surface& mesh, bool fragile, std::optional<Sampler> sampler) {
  BatchOptions options;
  options.fragile = fragile;
  options.request.sampler = sampler;
  options.auto_scan_preset = false;
  return resolve_batch(std::vector<Surface>{mesh}, options).scales[0];
}

struct MeshResult {
  std::map<SavedPrecision, double> whole, fragile;  // lowest over the motions
  double bump = 0, flagged = 0, kept = 0;
};

/// Repulsion steps instead of each preset's own (-1: the preset's), and the sampler (unset: the
/// preset's).
struct PresetOverride {
  int whole = -1, fragile = -1;
  std::optional<Sampler> sampler;
};

MeshResult measure(const Surface& mesh, int motions, const PresetOverride& overrides) {
  MeshResult r;
  const double diagonal = bounding_box_diagonal(mesh);
  FingerprintParams whole_params = params_for(mesh, false, overrides.sampler),
                    fragile_params = params_for(mesh, true, overrides.sampler);
  if (overrides.whole >= 0) whole_params.sampling.repulsion_iterations = overrides.whole;
  if (overrides.fragile >= 0) fragile_params.sampling.repulsion_iterations = overrides.fragile;
  const Fingerprint whole = fingerprint_surface(mesh, whole_params),
                    fragile = fingerprint_surface(mesh, fragile_params);
  for (SavedPrecision p : kPrecisions) r.whole[p] = r.fragile[p] = 1.0;
  for (int k = 0; k < motions; ++k) {
    const Eigen::Matrix4d motion = fixtures::random_rigid_motion(100 + k, diagonal).matrix();
    const Surface moved = fixtures::shuffled(transformed(mesh, motion), 200 + k);
    for (SavedPrecision p : kPrecisions) {
      const Surface copy = fixtures::resaved(moved, p);
      r.whole[p] = std::min(
          r.whole[p],
          estimate_resemblance(whole, fingerprint_surface(copy, whole.params)).resemblance);
      r.fragile[p] = std::min(
          r.fragile[p],
          estimate_resemblance(fragile, fingerprint_surface(copy, fragile.params)).resemblance);
    }
  }
  std::vector<bool> bumped;
  const Surface edited = fixtures::displaced_region(
      mesh, static_cast<int>(mesh.vertices.size() / 2), 0.10, 0.02 * diagonal, &bumped);
  const Fingerprint suspect = fingerprint_surface(edited, fragile.params);
  r.bump = estimate_resemblance(fragile, suspect).resemblance;
  const std::vector<RegionStatus> status = vertex_status(fragile, suspect, edited);
  double moved_count = 0, moved_flagged = 0, kept_count = 0, kept_unchanged = 0;
  for (std::size_t v = 0; v < status.size(); ++v) {
    const bool unchanged = status[v] == RegionStatus::Unchanged;
    if (bumped[v])
      ++moved_count, moved_flagged += !unchanged;
    else
      ++kept_count, kept_unchanged += unchanged;
  }
  r.flagged = moved_flagged / std::max(1.0, moved_count);
  r.kept = kept_unchanged / std::max(1.0, kept_count);
  return r;
}

struct Totals {
  int meshes = 0;
  std::map<SavedPrecision, std::vector<double>> whole, fragile;
  std::vector<double> bump, flagged, kept;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

int count_at_least(const std::vector<double>& v, double bound) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [&](double x) { return x >= bound; }));
}

void print_totals(const std::string& half, const Totals& t) {
  std::printf("\n%s: %d meshes\n\n", half.c_str(), t.meshes);
  std::printf("| preset | precision | mean of the lowest | lowest | meshes >= target |\n");
  std::printf("|---|---|---|---|---|\n");
  for (bool fragile : {false, true})
    for (SavedPrecision p : kPrecisions) {
      const std::vector<double>& v = (fragile ? t.fragile : t.whole).at(p);
      std::printf("| %s | %s | %.3f | %.3f | %d of %zu (>= %.2f) |\n",
                  fragile ? "fragile" : "whole shape", fixtures::to_string(p).c_str(), mean(v),
                  *std::min_element(v.begin(), v.end()), count_at_least(v, fragile ? 0.9 : 0.95),
                  v.size(), fragile ? 0.9 : 0.95);
    }
  int both = 0;
  for (std::size_t k = 0; k < t.kept.size(); ++k) both += t.flagged[k] >= 0.7 && t.kept[k] >= 0.9;
  std::printf(
      "\n| bump (fragile) | mean resemblance | bumped vertices flagged (mean) | meshes >= "
      "0.7 | untouched unchanged (mean) | meshes >= 0.9 | meshes with both |\n"
      "|---|---|---|---|---|---|---|\n| | %.3f | %.3f | %d | %.3f | %d | %d |\n",
      mean(t.bump), mean(t.flagged), count_at_least(t.flagged, 0.7), mean(t.kept),
      count_at_least(t.kept, 0.9), both);
}

int bench_main(int argc, char** argv) {
  CLI::App app("invariance at file precision: moved, re-saved copies and a local bump");
  std::string half = "both",
              list = std::string(SHAPEPRINT_SOURCE_DIR) + "/bench/alignment_testbed.tsv";
  std::string cgal;
  std::vector<std::string> only;
  int motions = 2;
  app.add_option("--half", half, "dev, val or both")->check(CLI::IsMember({"dev", "val", "both"}));
  app.add_option("--sets", list, "the list of meshes (half, scanner, source, path)");
  app.add_option("--cgal", cgal, "libcgal-demo's data folder; default $SHAPEPRINT_CGAL_DATA");
  app.add_option("--only", only, "only these mesh names");
  app.add_option("--motions", motions, "seeded rigid motions per mesh")->check(CLI::Range(1, 100));
  PresetOverride overrides;
  app.add_option("--whole-repulsion", overrides.whole, "repulsion steps of the whole-shape preset");
  app.add_option("--fragile-repulsion", overrides.fragile, "repulsion steps of the fragile preset");
  std::string sampler;
  app.add_option("--sampler", sampler,
                 "sampler of both presets (repulsion, hard-core); default: each preset's");
  CLI11_PARSE(app, argc, argv);
  if (!sampler.empty()) overrides.sampler = sampler_from_string(sampler);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing (SHAPEPRINT_DATA)\n"), 1;
  if (cgal.empty() && std::getenv("SHAPEPRINT_CGAL_DATA"))
    cgal = std::getenv("SHAPEPRINT_CGAL_DATA");
  const std::vector<bench::SetEntry> sets = bench::read_sets(list);
  for (const std::string h : {"dev", "val"}) {
    if (half != "both" && half != h) continue;
    std::printf("## %s half\n\n", h == "dev" ? "Development" : "Validation");
    std::printf(
        "| mesh | whole 6 / 7 digits / float32 | fragile 6 / 7 / float32 | bump | flagged "
        "/ untouched unchanged |\n|---|---|---|---|---|\n");
    Totals t;
    for (const bench::SetEntry& e : sets) {
      if (e.half != h) continue;
      if (!only.empty() && std::find(only.begin(), only.end(), e.name()) == only.end()) continue;
      if (e.source == "cgal" && cgal.empty())
        throw std::runtime_error(e.path + " needs --cgal (libcgal-demo's data)");
      const MeshResult r = measure(read_surface(e.file(data, cgal)), motions, overrides);
      std::printf("| %s | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f | %.3f | %.2f / %.2f |\n",
                  e.name().c_str(), r.whole.at(kPrecisions[0]), r.whole.at(kPrecisions[1]),
                  r.whole.at(kPrecisions[2]), r.fragile.at(kPrecisions[0]),
                  r.fragile.at(kPrecisions[1]), r.fragile.at(kPrecisions[2]), r.bump, r.flagged,
                  r.kept);
      std::fflush(stdout);
      ++t.meshes;
      for (SavedPrecision p : kPrecisions)
        t.whole[p].push_back(r.whole.at(p)), t.fragile[p].push_back(r.fragile.at(p));
      t.bump.push_back(r.bump), t.flagged.push_back(r.flagged), t.kept.push_back(r.kept);
    }
    if (t.meshes > 0) print_totals(h, t);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
