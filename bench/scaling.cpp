// Cost against tessellation and against the sample spacing: the bunny (bun_zipper.ply) after 0, 1
// and 2 rounds of midpoint subdivision (the same surface in 4x and 16x the triangles), and the
// original at several delta. Reading is excluded; peak resident memory is reported after each
// row (it only grows, so each row's figure bounds that row's need). Writes two plots.
//
//   build/bench/scaling [--jobs N] [--png-dir DIR]     (reads $SHAPEPRINT_DATA or ../shared/data)
#include <open3d/geometry/TriangleMesh.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>

#include "report_errors.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/plot/line_plot.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

double peak_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

Surface subdivided(const Surface& s, int rounds) {
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = s.vertices;
  mesh.triangles_ = s.triangles;
  auto fine = mesh.SubdivideMidpoint(rounds);
  Surface out;
  out.name = s.name;
  out.vertices = fine->vertices_;
  out.triangles = fine->triangles_;
  return out;
}

/// Seconds of the whole fingerprint (parameters, measure, samples, shingles, hashes), best of
/// `repeats`.
double fingerprint_seconds(const Surface& s, const ParameterRequest& request, int repeats,
                           std::size_t& shingles) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const FingerprintParams p = resolve_parameters(request, bounding_box_diagonal(s));
    shingles = fingerprint_surface(s, p).num_shingles;
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app{"fingerprint cost against tessellation and delta"};
  int jobs = 1, repeats = 3;
  std::string png_dir;
  app.add_option("--jobs", jobs, "threads (default 1)");
  app.add_option("--repeats", repeats, "runs per row; the fastest counts (default 3)");
  app.add_option("--png-dir", png_dir, "write scaling_triangles.png and scaling_delta.png here");
  CLI11_PARSE(app, argc, argv);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs);
  const auto path = fixtures::data_file("bunny/reconstruction/bun_zipper.ply");
  if (!path) {
    std::fprintf(stderr, "shared data missing: set SHAPEPRINT_DATA\n");
    return 1;
  }
  const Surface bunny = read_surface(*path);

  std::printf(
      "| triangles | vertices | shingles | seconds | x coarsest | peak MB "
      "|\n|---|---|---|---|---|---|\n");
  PlotSeries by_triangles{"bun_zipper, default parameters", {}, {}};
  double coarsest = 0;
  for (int rounds = 0; rounds <= 2; ++rounds) {
    const Surface s = rounds == 0 ? bunny : subdivided(bunny, rounds);
    std::size_t shingles = 0;
    const double seconds = fingerprint_seconds(s, ParameterRequest{}, repeats, shingles);
    if (rounds == 0) coarsest = seconds;
    std::printf("| %zu | %zu | %zu | %.3f | %.2f | %.0f |\n", s.triangles.size(), s.vertices.size(),
                shingles, seconds, seconds / coarsest, peak_megabytes());
    by_triangles.x.push_back(s.triangles.size() / 1e6);
    by_triangles.y.push_back(seconds);
    std::fflush(stdout);
  }

  std::printf("\n| delta (fraction of diagonal) | shingles | seconds |\n|---|---|---|\n");
  PlotSeries by_delta{"bun_zipper (69k triangles)", {}, {}};
  for (double fraction : {0.02, 0.015, 0.01, 0.007, 0.005}) {
    ParameterRequest request;
    request.delta_fraction = fraction;
    std::size_t shingles = 0;
    const double seconds = fingerprint_seconds(bunny, request, repeats, shingles);
    std::printf("| %.3f | %zu | %.3f |\n", fraction, shingles, seconds);
    by_delta.x.push_back(shingles / 1000.0);
    by_delta.y.push_back(seconds);
    std::fflush(stdout);
  }
  if (!png_dir.empty()) {
    write_line_plot_png(png_dir + "/scaling_triangles.png", "fingerprint cost vs tessellation",
                        "triangles (millions)", "seconds (one core)", {by_triangles});
    write_line_plot_png(png_dir + "/scaling_delta.png", "fingerprint cost vs sample count",
                        "shingles (thousands; delta 2 % .. 0.5 % of the diagonal)",
                        "seconds (one core)", {by_delta});
  }
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
