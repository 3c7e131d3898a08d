// Automatic alignment of the bunny range scans (issue 5, Figure 7) against their ground-truth
// poses: the fingerprint-guided heap (align_scans) next to the baseline of registering every
// pair with the same settings and joining the accepted pairs by a maximum spanning tree of their
// fitness. Prints registrations tried, wall time, components and per-scan errors (rotation in
// degrees, translation in % of the model's diagonal), relative to the first scan's frame.
//
//   build/bench/alignment [--delta D] [--rho R] [--voxel V] [--scans N] [--baseline]
//                         [--from-truth]
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "report_errors.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/alignment/free_space.h"
#include "shapeprint/alignment/refine_poses.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/plot/palette.h"
#include "shapeprint/plot/point_render.h"
#include "test_support.h"
#include "virtual_scanner.h"

namespace fs = std::filesystem;

using namespace shapeprint;

namespace {

using Clock = std::chrono::steady_clock;

struct Errors {
  double rotation_degrees, translation_percent;
};

/// Scan i's estimated pose relative to scan 0 against the ground truth's.
Errors pose_error(const Eigen::Matrix4d& est_i, const Eigen::Matrix4d& est_0,
                  const Eigen::Isometry3d& true_i, const Eigen::Isometry3d& true_0, double diag) {
  const Eigen::Matrix4d est = est_0.inverse() * est_i;
  const Eigen::Matrix4d truth = (true_0.inverse() * true_i).matrix();
  const Eigen::Matrix3d d = truth.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>();
  const double angle = std::acos(std::clamp((d.trace() - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  const double shift = (est.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm();
  return {angle, 100 * shift / diag};
}

void report(const char* method, const std::vector<fixtures::PosedScan>& scans,
            const std::vector<Eigen::Matrix4d>& poses, const std::vector<std::vector<int>>& comps,
            std::size_t registrations, double seconds, double diag) {
  double worst_r = 0, worst_t = 0;
  std::printf("\n### %s\n\n%zu registrations, %.1f s, %zu component(s):", method, registrations,
              seconds, comps.size());
  for (const auto& c : comps) {
    std::printf(" {");
    for (int i : c) std::printf(" %s", scans[i].name.c_str());
    std::printf(" }");
  }
  std::printf(
      "\n\n| scan | rotation error (deg) | translation error (%% of diagonal) |\n|---|---|---|\n");
  const auto& first =
      *std::find_if(comps.begin(), comps.end(), [](const auto& c) { return c.front() == 0; });
  for (int i : first) {
    const Errors e = pose_error(poses[i], poses[0], scans[i].to_world, scans[0].to_world, diag);
    worst_r = std::max(worst_r, e.rotation_degrees),
    worst_t = std::max(worst_t, e.translation_percent);
    std::printf("| %s | %.3f | %.3f |\n", scans[i].name.c_str(), e.rotation_degrees,
                e.translation_percent);
  }
  std::printf("\nworst: %.3f deg, %.3f %% (scans in the first scan's component: %zu of %zu)\n",
              worst_r, worst_t, first.size(), scans.size());
}

/// Worst pose error over every component (each relative to its first scan) against `truth`;
/// `displacement` (if given) gets the worst distance, in % of `diag`, between where the estimated
/// and the true pose put each scan's centroid (`centroids`, in the scans' own frames). The
/// translation error is that of the scanner's position, which a rotation error moves by its
/// lever arm (the virtual scanner stands 1.5 diagonals from the object).
Errors worst_error(const ScanAlignment& a, const std::vector<Eigen::Isometry3d>& truth, double diag,
                   const std::vector<Eigen::Vector3d>& centroids = {},
                   double* displacement = nullptr) {
  Errors worst{0, 0};
  if (displacement) *displacement = 0;
  for (const auto& c : a.components)
    for (int i : c) {
      const Errors e =
          pose_error(a.to_common[i], a.to_common[c.front()], truth[i], truth[c.front()], diag);
      worst.rotation_degrees = std::max(worst.rotation_degrees, e.rotation_degrees);
      worst.translation_percent = std::max(worst.translation_percent, e.translation_percent);
      if (!displacement) continue;
      const Eigen::Matrix4d est = a.to_common[c.front()].inverse() * a.to_common[i];
      const Eigen::Matrix4d want = (truth[c.front()].inverse() * truth[i]).matrix();
      const Eigen::Vector4d p = centroids[i].homogeneous();
      *displacement = std::max(*displacement, 100 * (est * p - want * p).norm() / diag);
    }
  return worst;
}

/// Virtual scan sets (test/support/virtual_scanner.h) of `meshes`, aligned as `shapeprint align`
/// would, twice each to check that the result repeats. Returns the process exit status.
int virtual_sets(const std::string& data, const std::vector<std::string>& meshes,
                 const AlignmentOptions& base, bool verbose, const std::string& png_dir) {
  const fs::path dir =
      fs::temp_directory_path() / ("shapeprint-align-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::printf("## Virtual scan sets (8 views around at 15 deg, 2 from above)\n\n");
  std::printf(
      "| mesh | scans | components | registrations (budget) | worst rotation deg | "
      "worst translation %% | worst centroid displacement %% | from verified motion | guess "
      "checks | repeats | seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  int whole = 0, exact = 0, repeat = 0, placed = 0, both = 0, both_placed = 0;
  for (const std::string& relative : meshes) {
    const Surface mesh = read_surface(data + "/" + relative);
    std::vector<Surface> surfaces;
    std::vector<Eigen::Isometry3d> truth;
    for (const auto& v : fixtures::virtual_scans(mesh, {})) {
      const std::string path = (dir / (v.name + ".ply")).string();
      write_surface(v.scan, path);
      ReadOptions scanner_at_origin;  // the scan is in its scanner's frame
      scanner_at_origin.viewpoint = Eigen::Vector3d::Zero();
      surfaces.push_back(read_surface(path, scanner_at_origin));
      truth.push_back(v.to_world);
    }
    const double reference = reference_diagonal(surfaces);
    ParameterRequest request;
    make_alignment_preset(request);
    const FingerprintParams params = resolve_parameters(request, reference);
    AlignmentOptions options = base;
    options.registration.voxel_size = default_voxel_size(surfaces);
    const auto start = Clock::now();
    std::vector<Fingerprint> fps(surfaces.size());
    tbb::parallel_for(std::size_t{0}, surfaces.size(),
                      [&](std::size_t i) { fps[i] = fingerprint_surface(surfaces[i], params); });
    const double diag = bounding_box_diagonal(mesh);
    std::vector<std::vector<Eigen::Vector3d>> world(surfaces.size());
    for (std::size_t i = 0; verbose && i < surfaces.size(); ++i)
      world[i] = transformed(surfaces[i].vertices, truth[i].matrix());
    // The share of the source scans' points (in their true poses) within 1 % of the diagonal of
    // the target scans': whether the pair could register at all.
    auto true_overlap = [&](const std::vector<int>& source, const std::vector<int>& target) {
      std::vector<Eigen::Vector3d> from, to;
      for (int i : source) from.insert(from.end(), world[i].begin(), world[i].end());
      for (int i : target) to.insert(to.end(), world[i].begin(), world[i].end());
      return fixtures::overlap_fraction(from, to, 0.01 * diag);
    };
    // "scan 3", or a group's members "scans {3* 5 7}", * marking the one registered.
    auto list = [](const std::vector<int>& scans, int via) {
      if (scans.size() == 1) return "scan " + std::to_string(scans[0]);
      std::string out;
      for (int i : scans)
        out += (out.empty() ? "" : " ") + std::to_string(i) + (i == via ? "*" : "");
      return "scans {" + out + "}";
    };
    const ScanAlignment a = align_scans(surfaces, fps, options, [&](const RegistrationAttempt& t) {
      if (!verbose) return;
      Errors e{NAN, NAN};
      if (t.source_scan >= 0)
        e = pose_error(t.result.source_to_target, Eigen::Matrix4d::Identity(), truth[t.source_scan],
                       truth[t.target_scan], diag);
      else  // a group's frame is its first member's (align_scans keeps the target's frame)
        e = pose_error(t.result.source_to_target, Eigen::Matrix4d::Identity(),
                       truth[t.source_scans[0]], truth[t.target_scans[0]], diag);
      std::fprintf(
          stderr,
          "  %s onto %s%s: verified %.3f r %.3f fitness %.3f rmse/voxel %.3f "
          "normals %.3f stability %.4f free-space %.3f %s %s "
          "(error %.1f deg, %.1f %%; true overlap %.2f)\n",
          list(t.source_scans, t.source_scan).c_str(), list(t.target_scans, t.target_scan).c_str(),
          t.source_scan >= 0 ? " (via single scans)" : "", t.verified, t.resemblance,
          t.result.fitness, t.result.rmse / options.registration.voxel_size,
          t.result.normal_agreement, t.result.stability, t.result.free_space_violation,
          t.result.used_guess ? "guess" : "ransac", t.result.accepted ? "ACCEPTED" : "rejected",
          e.rotation_degrees, e.translation_percent,
          t.source_scan >= 0 ? true_overlap({t.source_scan}, {t.target_scan})
                             : true_overlap(t.source_scans, t.target_scans));
      // A wrong pose between two scans: would the true pose have passed, and fitted as well?
      const bool single =
          t.source_scan >= 0 || (t.source_scans.size() == 1 && t.target_scans.size() == 1);
      if (!t.result.accepted || !single || !(e.rotation_degrees > 2)) return;
      const int s = t.source_scan >= 0 ? t.source_scan : t.source_scans[0];
      const int g = t.source_scan >= 0 ? t.target_scan : t.target_scans[0];
      const PairRegistration at_truth = check_guess(surfaces[s], surfaces[g], options.registration,
                                                    (truth[g].inverse() * truth[s]).matrix(),
                                                    own_view(surfaces[s]), own_view(surfaces[g]));
      std::fprintf(
          stderr,
          "    from the true pose: fitness %.3f rmse/voxel %.3f normals %.3f stability %.4f "
          "free-space %.3f %s\n",
          at_truth.fitness, at_truth.rmse / options.registration.voxel_size,
          at_truth.normal_agreement, at_truth.stability, at_truth.free_space_violation,
          at_truth.accepted ? "passes" : "fails");
    });
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const ScanAlignment b = align_scans(surfaces, fps, options);
    bool same = a.components == b.components && a.attempts.size() == b.attempts.size();
    for (std::size_t i = 0; same && i < a.to_common.size(); ++i)
      same = a.to_common[i] == b.to_common[i];
    std::vector<Eigen::Vector3d> centroids;
    for (const Surface& x : surfaces)
      centroids.push_back(Eigen::Map<const Eigen::Matrix3Xd>(x.vertices[0].data(), 3,
                                                             static_cast<int>(x.vertices.size()))
                              .rowwise()
                              .mean());
    double displacement = 0;
    const Errors e = worst_error(a, truth, diag, centroids, &displacement);
    for (std::size_t c = 0; verbose && c < a.components.size(); ++c) {
      std::fprintf(stderr, "  component %zu, errors per scan:", c);
      for (int i : a.components[c]) {
        const int first = a.components[c].front();
        const Errors s =
            pose_error(a.to_common[i], a.to_common[first], truth[i], truth[first], diag);
        std::fprintf(stderr, " %d: %.2f deg %.2f %%;", i, s.rotation_degrees,
                     s.translation_percent);
      }
      std::fprintf(stderr, "\n");
    }
    const std::size_t guessed = std::count_if(a.attempts.begin(), a.attempts.end(), [](auto& t) {
      return t.result.accepted && t.result.used_guess;
    });
    const int budget = default_registration_budget(surfaces.size());
    std::printf("| %s | %zu | %zu | %zu (%d) | %.2f | %.2f | %.2f | %zu | %zu | %s | %.1f |\n",
                fs::path(relative).stem().c_str(), surfaces.size(), a.components.size(),
                a.attempts.size(), budget, e.rotation_degrees, e.translation_percent, displacement,
                guessed, a.guess_checks, same ? "yes" : "no", seconds);
    std::fflush(stdout);
    if (!png_dir.empty()) {
      // The largest component as aligned (in its first scan's frame), coloured by scan.
      const auto& largest =
          *std::max_element(a.components.begin(), a.components.end(),
                            [](const auto& x, const auto& y) { return x.size() < y.size(); });
      std::vector<Eigen::Vector3d> points, colours;
      std::vector<std::pair<std::string, Eigen::Vector3d>> legend;
      for (int i : largest) {
        const auto c = categorical_colour(i);
        const Eigen::Vector3d colour(c[0], c[1], c[2]);
        for (const Eigen::Vector3d& p : transformed(surfaces[i].vertices, a.to_common[i]))
          points.push_back(p), colours.push_back(colour);
        legend.push_back({"view " + std::to_string(i), colour});
      }
      const std::string stem = fs::path(relative).stem().string();
      char title[160];
      std::snprintf(title, sizeof title, "%s: %zu virtual scans as aligned (worst error %.1f deg)",
                    stem.c_str(), largest.size(), e.rotation_degrees);
      write_point_render_png(png_dir + "/" + stem + "_aligned.png", title, points, colours, legend);
    }
    const bool right = e.rotation_degrees <= 2 && e.translation_percent <= 1;
    const bool right_at_centroid = e.rotation_degrees <= 2 && displacement <= 1;
    whole += a.components.size() == 1;
    exact += right;
    placed += right_at_centroid;
    both += right && a.components.size() == 1;
    both_placed += right_at_centroid && a.components.size() == 1;
    repeat += same;
  }
  std::printf(
      "\none component: %d of %zu; every accepted pose within 2 deg and 1 %%: %d of %zu (both: "
      "%d); within 2 deg and 1 %% at the scans' centroids: %d (both: %d); same result twice: %d "
      "of %zu\n",
      whole, meshes.size(), exact, meshes.size(), both, placed, both_placed, repeat, meshes.size());
  fs::remove_all(dir);
  return 0;
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app("fingerprint-guided scan alignment vs exhaustive pairwise registration");
  double delta = 0, rho = 0, voxel = 0;  // 0: as `shapeprint align` chooses them
  std::size_t count = 0;
  bool baseline = false;
  app.add_option("--delta", delta, "default 1 % of the largest scan's diagonal");
  app.add_option("--rho", rho, "default 7 %");
  app.add_option("--voxel", voxel, "registration voxel (absolute); default 1 %");
  app.add_option("--scans", count, "use the first N scans of bun.conf (0 = all)");
  app.add_flag("--baseline", baseline, "also register every pair");
  bool from_truth = false;
  app.add_flag("--from-truth", from_truth,
               "also refine jointly from the ground-truth poses: how far the data move bun.conf, "
               "and the guided poses against where that refinement ends");
  std::vector<std::string> virtual_meshes;
  bool virtual_default = false, no_guess = false, verbose = false;
  app.add_flag("--verbose", verbose, "virtual sets: every registration with its true error");
  std::string png_dir;
  app.add_option("--png-dir", png_dir, "virtual sets: write MESH_aligned.png (largest component)");
  double min_fitness = RegistrationOptions{}.min_fitness;
  int rounds = RefinementOptions{}.rounds;
  app.add_option("--refinement-rounds", rounds, "joint refinement steps at the end (0: none)");
  app.add_option("--min-fitness", min_fitness, "accept: share of the smaller cloud matched");
  double max_free_space = RegistrationOptions{}.max_free_space_violation;
  app.add_option("--max-free-space", max_free_space,
                 "virtual sets: refuse a pose that puts more than this share of points where a "
                 "scanner saw empty space");
  app.add_flag("--no-guess", no_guess, "register from FPFH + RANSAC only, not the verified motion");
  app.add_option("--virtual", virtual_meshes,
                 "align virtual scan sets of these meshes (relative to the data folder) instead");
  app.add_flag("--virtual-default", virtual_default,
               "align virtual scan sets of 21 shared meshes of different classes instead");
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing\n"), 1;
  if (virtual_default) {
    const std::string shrec = "retrieval/shrec07_watertight/";
    for (const char* name :
         {"airplane_061", "airplane_073", "ant_081",     "ant_092",   "bust_301",
          "bust_310",     "cup_033",      "cup_036",     "fish_224",  "fish_237",
          "fourleg_386",  "fourleg_399",  "hand_184",    "hand_200",  "human_001",
          "human_012",    "octopus_121",  "octopus_129", "teddy_162", "teddy_175"})
      virtual_meshes.push_back(shrec + name + ".off");
    virtual_meshes.push_back("articulated/tosca/cat0.off");
  }
  AlignmentOptions options;
  options.start_from_verified = !no_guess;
  options.registration.min_fitness = min_fitness;
  options.registration.max_free_space_violation = max_free_space;
  options.refinement.rounds = rounds;
  if (!virtual_meshes.empty()) return virtual_sets(data, virtual_meshes, options, verbose, png_dir);
  std::vector<fixtures::PosedScan> scans = fixtures::bunny_scans(data);
  if (count > 0 && count < scans.size()) scans.resize(count);
  const double diag =
      bounding_box_diagonal(read_surface(data + "/bunny/reconstruction/bun_zipper.ply"));

  std::vector<Surface> surfaces;
  for (const auto& s : scans) surfaces.push_back(s.scan);
  const double reference = reference_diagonal(surfaces);
  ParameterRequest request;
  make_alignment_preset(request);
  if (delta > 0) request.delta = delta;
  if (rho > 0) request.rho = rho;
  const FingerprintParams params = resolve_parameters(request, reference);
  delta = params.sampling.delta, rho = params.shingles.rho;
  options.registration.voxel_size = voxel = voxel > 0 ? voxel : default_voxel_size(surfaces);

  auto start = Clock::now();
  std::vector<Fingerprint> fps(scans.size());
  tbb::parallel_for(std::size_t{0}, scans.size(),
                    [&](std::size_t i) { fps[i] = fingerprint_surface(surfaces[i], params); });
  const double fingerprinting = std::chrono::duration<double>(Clock::now() - start).count();
  const ScanAlignment a = align_scans(surfaces, fps, options, [&](const RegistrationAttempt& t) {
    std::fprintf(
        stderr,
        "tried r=%.3f hints=%zu: fitness %.3f rmse %.5f normals %.3f stability %.4f %s %s\n",
        t.resemblance, t.hints, t.result.fitness, t.result.rmse, t.result.normal_agreement,
        t.result.stability,
        t.result.used_guess   ? "from the verified motion"
        : t.result.used_hints ? "RANSAC on the hints"
                              : "RANSAC on the whole clouds",
        t.result.accepted ? "ACCEPTED" : "rejected");
  });
  const double guided = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("## Bunny scans: %zu scans, delta %.4g, rho %.4g, voxel %.4g, model diagonal %.4f\n",
              scans.size(), delta, rho, voxel, diag);
  report("fingerprint-guided (fingerprinting included)", scans, a.to_common, a.components,
         a.attempts.size(), guided, diag);
  std::printf("(fingerprinting alone: %.1f s)\n", fingerprinting);
  if (from_truth) {
    // bun.conf is itself a registration; the same joint refinement `align` ends with, started
    // at it, shows how far the scans' own overlaps would move it.
    std::vector<Eigen::Matrix4d> truth;
    std::vector<int> all;
    for (std::size_t i = 0; i < scans.size(); ++i) {
      truth.push_back((scans[0].to_world.inverse() * scans[i].to_world).matrix());
      all.push_back(static_cast<int>(i));
    }
    start = Clock::now();
    const RefinedPoses refined =
        refine_poses(surfaces, truth, {all}, options.registration, options.refinement);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    report("joint refinement started at the ground truth, against the ground truth", scans,
           refined.to_common, {all}, refined.registrations, seconds, diag);
    std::vector<fixtures::PosedScan> refined_truth = scans;
    for (std::size_t i = 0; i < scans.size(); ++i)
      refined_truth[i].to_world = scans[0].to_world * Eigen::Isometry3d(refined.to_common[i]);
    report("fingerprint-guided, against the refined ground truth", refined_truth, a.to_common,
           a.components, a.attempts.size(), guided, diag);
  }
  if (!baseline) return 0;

  start = Clock::now();
  struct Edge {
    double fitness;
    int a, b;
    Eigen::Matrix4d a_to_b;
  };
  std::vector<Edge> edges;
  std::size_t tried = 0;
  for (std::size_t i = 0; i < scans.size(); ++i)
    for (std::size_t j = i + 1; j < scans.size(); ++j) {
      const PairRegistration r =
          register_pair(surfaces[i], surfaces[j], {}, {}, options.registration);
      ++tried;
      const Errors e = pose_error(r.source_to_target, Eigen::Matrix4d::Identity(),
                                  scans[i].to_world, scans[j].to_world, diag);
      std::fprintf(
          stderr,
          "pair %s %s: fitness %.3f rmse %.5f normals %.3f stability %.4f -> %s (error %.2f deg, "
          "%.2f %%)\n",
          scans[i].name.c_str(), scans[j].name.c_str(), r.fitness, r.rmse, r.normal_agreement,
          r.stability, r.accepted ? "accepted" : "rejected", e.rotation_degrees,
          e.translation_percent);
      if (r.accepted) edges.push_back({r.fitness, int(i), int(j), r.source_to_target});
    }
  // Maximum spanning forest by fitness; poses by walking it from each component's first scan.
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return x.fitness > y.fitness; });
  std::vector<int> parent(scans.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  std::vector<std::vector<std::pair<int, Eigen::Matrix4d>>> tree(scans.size());
  for (const Edge& e : edges)
    if (find(e.a) != find(e.b)) {
      parent[find(e.a)] = find(e.b);
      tree[e.a].push_back({e.b, e.a_to_b.inverse()});  // maps b's frame into a's
      tree[e.b].push_back({e.a, e.a_to_b});
    }
  std::vector<Eigen::Matrix4d> poses(scans.size(), Eigen::Matrix4d::Identity());
  std::vector<bool> seen(scans.size(), false);
  std::vector<std::vector<int>> comps;
  for (std::size_t root = 0; root < scans.size(); ++root) {
    if (seen[root]) continue;
    std::vector<int> stack = {int(root)}, members;
    seen[root] = true;
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      members.push_back(x);
      for (const auto& [y, y_to_x] : tree[x])
        if (!seen[y]) seen[y] = true, poses[y] = poses[x] * y_to_x, stack.push_back(y);
    }
    std::sort(members.begin(), members.end());
    comps.push_back(members);
  }
  const double exhaustive = std::chrono::duration<double>(Clock::now() - start).count();
  report("baseline: every pair registered", scans, poses, comps, tried, exhaustive, diag);
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
