// Automatic alignment of the bunny range scans (issue 5, Figure 7) against their ground-truth
// poses: the fingerprint-guided heap (align_scans) next to the baseline of registering every
// pair with the same settings and joining the accepted pairs by a maximum spanning tree of their
// fitness. Prints registrations tried, wall time, components and per-scan errors (rotation in
// degrees, translation in % of the model's diagonal), relative to the first scan's frame.
//
//   build/bench/alignment [--delta D] [--rho R] [--voxel V] [--scans N] [--baseline]
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("fingerprint-guided scan alignment vs exhaustive pairwise registration");
  double delta = 0, rho = 0, voxel = 0;  // 0: as `shapeprint align` chooses them
  std::size_t count = 0;
  bool baseline = false;
  app.add_option("--delta", delta, "default 1 % of the largest scan's diagonal");
  app.add_option("--rho", rho, "default 7 %");
  app.add_option("--voxel", voxel, "registration voxel (absolute); default 1 %");
  app.add_option("--scans", count, "use the first N scans of bun.conf (0 = all)");
  app.add_flag("--baseline", baseline, "also register every pair");
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing\n"), 1;
  std::vector<fixtures::PosedScan> scans = fixtures::bunny_scans(data);
  if (count > 0 && count < scans.size()) scans.resize(count);
  const double diag =
      bounding_box_diagonal(read_surface(data + "/bunny/reconstruction/bun_zipper.ply"));

  std::vector<Surface> surfaces;
  std::vector<const Surface*> pointers;
  for (const auto& s : scans) surfaces.push_back(s.scan);
  for (const Surface& s : surfaces) pointers.push_back(&s);
  const double reference = reference_diagonal(pointers);
  ParameterRequest request;
  request.rho_fraction = 0.07;  // as `shapeprint align`
  if (delta > 0) request.delta = delta;
  if (rho > 0) request.rho = rho;
  const FingerprintParams params = resolve_parameters(request, reference);
  delta = params.delta, rho = params.rho;
  AlignmentOptions options;
  options.registration.voxel_size = voxel = voxel > 0 ? voxel : 0.01 * reference;

  auto start = Clock::now();
  std::vector<Fingerprint> fps(scans.size());
  tbb::parallel_for(std::size_t{0}, scans.size(),
                    [&](std::size_t i) { fps[i] = fingerprint_surface(surfaces[i], params); });
  const double fingerprinting = std::chrono::duration<double>(Clock::now() - start).count();
  const ScanAlignment a = align_scans(surfaces, fps, options, [&](const RegistrationAttempt& t) {
    std::fprintf(stderr, "tried r=%.3f hints=%zu: fitness %.3f rmse %.5f normals %.3f %s %s\n",
                 t.resemblance, t.hints, t.result.fitness, t.result.rmse, t.result.normal_agreement,
                 t.result.used_hints ? "hinted" : "whole",
                 t.result.accepted ? "ACCEPTED" : "rejected");
  });
  const double guided = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("## Bunny scans: %zu scans, delta %.4g, rho %.4g, voxel %.4g, model diagonal %.4f\n",
              scans.size(), delta, rho, voxel, diag);
  report("fingerprint-guided (fingerprinting included)", scans, a.to_common, a.components,
         a.attempts.size(), guided, diag);
  std::printf("(fingerprinting alone: %.1f s)\n", fingerprinting);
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
          "pair %s %s: fitness %.3f rmse %.5f normals %.3f -> %s (error %.2f deg, %.2f %%)\n",
          scans[i].name.c_str(), scans[j].name.c_str(), r.fitness, r.rmse, r.normal_agreement,
          r.accepted ? "accepted" : "rejected", e.rotation_degrees, e.translation_percent);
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
}
