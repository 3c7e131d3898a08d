// shapeprint align SCANS... -o DIR: automatic scan alignment (Figure 7). Fingerprints decide
// which pairs are worth a global registration; see alignment/align_scans.h.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/align_scan_set.h"
#include "shapeprint/applications/motion_json.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/plot/palette.h"
#include "shapeprint/plot/point_render.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct AlignCommand {
  std::vector<std::string> scans;
  std::string out;
  bool json = false;
  ScanSetOptions options;
  ShapeOptions shape;
};

std::string group_text(const std::vector<int>& scans, const std::vector<std::string>& names) {
  std::string s = "{";
  for (std::size_t k = 0; k < scans.size(); ++k) s += (k ? " " : "") + names[scans[k]];
  return s + "}";
}

void run(const AlignCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  prepare_output_folder(c.out);
  std::vector<std::string> names;
  for (const std::string& p : c.scans) names.push_back(shape_name(p));
  const std::vector<Surface> surfaces =
      read_surfaces(c.scans, c.shape.read_options(), !c.shape.quiet);
  ScanSetOptions options = c.options;
  options.batch = c.shape.batch_options();
  std::ofstream log;
  // Once the scans have passed align_scan_set's checks, before the work.
  auto begin_output = [&](const BatchParameters& p) {
    c.shape.report(p);
    log.open(std::filesystem::path(c.out) / "log.tsv");
    log << "attempt\tsource\ttarget\tvia\tresemblance\tconsensus\tverified\thints\tstart\t"
           "fitness\trmse\tnormal_agreement\tstability\tfree_space\t"
           "accepted\trefusal\tconfidence\n";
  };
  int attempt_number = 0;
  auto on_attempt = [&](const RegistrationAttempt& t) {
    ++attempt_number;
    const std::string via =
        t.source_scan < 0 ? "groups" : names[t.source_scan] + " onto " + names[t.target_scan];
    const char* start = t.result.used_guess ? "consensus motion" : "RANSAC";
    log << attempt_number << '\t' << group_text(t.source_scans, names) << '\t'
        << group_text(t.target_scans, names) << '\t' << via << '\t' << t.resemblance << '\t'
        << t.consensus << '\t' << t.verified << '\t' << t.hints << '\t' << start << '\t'
        << t.result.fitness << '\t' << t.result.rmse << '\t' << t.result.normal_agreement << '\t'
        << t.result.stability << '\t' << t.result.free_space_violation << '\t'
        << (t.result.accepted ? "yes" : "no") << '\t' << to_string(t.result.refusal) << '\t'
        << t.confidence << '\n';
    if (!c.shape.quiet)
      std::fprintf(stderr,
                   "registration %d: %s onto %s (%s; verified %.3f, resemblance %.3f): fitness "
                   "%.3f, rmse %.3g, from the %s: %s\n",
                   attempt_number, group_text(t.source_scans, names).c_str(),
                   group_text(t.target_scans, names).c_str(), via.c_str(), t.verified,
                   t.resemblance, t.result.fitness, t.result.rmse, start,
                   t.result.accepted ? "accepted" : "rejected");
  };
  const ScanSetAlignment set =
      align_scan_set(surfaces, options, !c.shape.quiet, c.scans, begin_output, on_attempt);
  const ScanAlignment& a = set.alignment;

  // One coloured cloud per component, largest first; a picture of the largest.
  const std::vector<std::vector<int>>& components = set.components_by_size;
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t k = 0; k < components.size(); ++k) {
    ComponentCloud cloud = component_cloud(surfaces, a, components[k]);
    Surface& merged = cloud.points;
    merged.name = "component " + std::to_string(k + 1);
    std::vector<Eigen::Vector3d> colours;
    for (int i : cloud.scan_of_point) {
      const auto rgb = categorical_colour(i);
      colours.emplace_back(rgb[0], rgb[1], rgb[2]);
    }
    std::vector<std::pair<std::string, Eigen::Vector3d>> legend;
    for (int i : components[k]) {
      const auto rgb = categorical_colour(i);
      legend.push_back({names[i], Eigen::Vector3d(rgb[0], rgb[1], rgb[2])});
    }
    const std::string ply =
        (std::filesystem::path(c.out) / ("component_" + std::to_string(k + 1) + ".ply")).string();
    write_surface(merged, ply, colours);
    files.push_back(ply);
    if (k == 0) {
      const std::string png = (std::filesystem::path(c.out) / "aligned.png").string();
      write_point_render_png(png,
                             "aligned scans (" + std::to_string(components[0].size()) + " of " +
                                 std::to_string(surfaces.size()) + "), coloured by scan",
                             merged.vertices, colours, legend);
      files.push_back(png);
    }
  }

  nlohmann::json transforms = nlohmann::json::object(), confidence = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size(); ++i) {
    transforms[names[i]] = motion_to_json(a.to_common[i]);
    confidence[names[i]] = a.confidence[i];
  }
  nlohmann::json apart = nlohmann::json::array();
  for (std::size_t k = 0; k < components.size() && components.size() > 1; ++k) {
    nlohmann::json list = nlohmann::json::array();
    for (int i : components[k]) list.push_back(names[i]);
    apart.push_back({{"scans", list}, {"reason", set.apart_reasons[k]}});
  }
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& comp : components) {
    nlohmann::json list = nlohmann::json::array();
    for (int i : comp) list.push_back(names[i]);
    comps.push_back(list);
  }
  // Each pair of a component: how much of one scan lies on the other in the poses found.
  nlohmann::json overlaps = nlohmann::json::object();
  for (const auto& comp : a.components)
    for (int i : comp)
      for (int j : comp)
        if (i != j) overlaps[names[i]][names[j]] = a.overlaps[i][j];
  // Every pair: that overlap within a component, the fingerprints' verified overlap across.
  nlohmann::json evidence = nlohmann::json::object();
  const std::vector<std::vector<double>> scores = overlap_evidence(set);
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < names.size(); ++j)
      if (i != j) evidence[names[i]][names[j]] = scores[i][j];
  const nlohmann::json result = {
      {"transforms", transforms},
      {"components", comps},
      {"confidence", confidence},
      {"apart", apart},
      {"registrations", a.attempts.size()},
      {"guess_checks", a.guess_checks},
      {"overlaps", overlaps},
      {"overlap_evidence", evidence},
      {"refinement",
       {{"registrations", a.refinement_registrations}, {"accepted", a.refined_poses}}},
      {"accepted", set.accepted},
      {"voxel", set.voxel_size},
      {"parameters", to_json(set.params)},
      {"files", files}};
  const std::string json_path = (std::filesystem::path(c.out) / "alignment.json").string();
  write_atomically(json_path, [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << result.dump(2) << "\n";
    if (!out) throw InputError(json_path, "cannot write the file");
  });
  if (c.json) {
    print_json(result);
    return;
  }
  std::printf("%zu registrations tried", a.attempts.size());
  if (a.guess_checks > 0) std::printf(" (candidates ranked by %zu ICP checks)", a.guess_checks);
  std::printf("; %zu component(s)", components.size());
  if (a.refinement_registrations > 0)
    std::printf("; %zu of %zu poses refined against all the other scans", a.refined_poses,
                a.refinement_registrations);
  std::printf("\n");
  for (std::size_t k = 0; k < components.size(); ++k)
    std::printf("  %s%s%s\n", group_text(components[k], names).c_str(),
                set.apart_reasons[k].empty() ? "" : ": ", set.apart_reasons[k].c_str());
  if (components.size() > 1)
    std::printf("scans in different components could not be joined (see %s/log.tsv)\n",
                c.out.c_str());
  std::printf("wrote %s/alignment.json, log.tsv, component_*.ply, aligned.png\n", c.out.c_str());
}

}  // namespace

void register_align_command(CLI::App& app) {
  auto c = std::make_shared<AlignCommand>();
  c->shape.batch = alignment_batch_defaults();  // align has its own preset (rho 7 %, delta 1 %)
  CLI::App* sub = app.add_subcommand(
      "align",
      "align range scans into one frame, registering only pairs that fingerprints "
      "say overlap");
  sub->add_option("scans", c->scans, "point clouds (or meshes), at least two")->required();
  sub->add_option("-o,--out", c->out,
                  "folder for alignment.json, log.tsv, component_K.ply (coloured by scan) and "
                  "aligned.png")
      ->required();
  sub->add_flag("--json", c->json,
                "print {transforms: {scan: 4x4 rows}, components, registrations, ...}");
  sub->add_option("--voxel", c->options.alignment.registration.voxel_size,
                  "registration voxel (length); default 1% of the largest scan's diagonal")
      ->check(positive());
  RegistrationOptions& r = c->options.alignment.registration;
  sub->add_option("--min-fitness", r.min_fitness, "accept: share of the smaller cloud matched")
      ->capture_default_str();
  sub->add_option("--max-rmse", r.max_rmse, "accept: inlier RMSE at most this, in voxels")
      ->capture_default_str();
  sub->add_option("--min-normal-agreement", r.min_normal_agreement,
                  "accept: share of inlier pairs with normals within 45 degrees")
      ->capture_default_str();
  sub->add_option("--min-stability", r.min_stability,
                  "accept: how firmly the overlap holds the pose (0: scans that can slide on "
                  "each other, such as views of a cup turned about its axis, are accepted too)")
      ->capture_default_str();
  sub->add_option("--max-free-space", r.max_free_space_violation,
                  "accept, for scans with a --viewpoint: share of either scan's points that lie "
                  "where the other's scanner saw empty space at most this")
      ->check(within(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--ambiguity-ratio", r.ambiguity_ratio,
                  "refuse a pair whose consensus motion and RANSAC give two distinct passing "
                  "poses, the worse fitting at least this share of the better (0: keep the "
                  "better)")
      ->check(within(0.0, 1.0))
      ->capture_default_str();
  sub->add_flag("!--forget-refusals", c->options.alignment.remember_refusals,
                "join scans even after a registration of some of them fitted the shape and was "
                "refused for its RMSE or for free space (by default no such join is tried "
                "again)");
  sub->add_option("--min-resemblance", c->options.alignment.min_resemblance,
                  "pairs whose smaller side is contained less in the larger (estimated from the "
                  "resemblance) are never registered")
      ->check(within(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--max-registrations", c->options.alignment.max_registrations,
                  "registrations tried at most; 0: floor(1.5 (n - 1)) for n scans")
      ->check(non_negative())
      ->capture_default_str();
  sub->add_flag("!--no-guess-checks", c->options.alignment.check_guesses,
                "rank candidate pairs without an ICP check of each pair's consensus motion "
                "(faster, worse on self-similar shapes)");
  sub->add_flag("!--rank-by-consensus", c->options.alignment.rank_by_verified_overlap,
                "rank candidate pairs by their consensus (under 1 ms a pair) instead of their "
                "verified overlap (30-60 ms a pair; joins more sets in one component)");
  sub->add_option("--refinement-rounds", c->options.alignment.refinement.rounds,
                  "at the end, register every scan again onto all the others of its component, "
                  "this many times (0: keep the poses of the registrations)")
      ->check(non_negative())
      ->capture_default_str();
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
