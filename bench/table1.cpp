// The paper's Table 1 for the shared meshes: seconds per stage of the fingerprint computation at
// m = 1000 (sampling, spin images, Rabin hashing, min-hash), next to the paper's figures (3 GHz
// Pentium 4), with reading the file, resolving the parameters and writing the .fp around them.
// (One comparison's cost: build/bench/micro.)
//
//   build/bench/table1 [--jobs N]      (reads $SHAPEPRINT_DATA or ../shared/data)
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "report_errors.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

int bench_main(int argc, char** argv) {
  CLI::App app{"the paper's Table 1: seconds per stage of the fingerprint of the shared meshes"};
  int jobs = 0;
  app.add_option("--jobs", jobs, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  std::unique_ptr<tbb::global_control> threads;
  if (jobs > 0)
    threads =
        std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, jobs);
  const std::string dir = fixtures::data_dir();
  if (dir.empty()) {
    std::fprintf(stderr, "shared data missing: set SHAPEPRINT_DATA\n");
    return 1;
  }
  struct Row {
    std::string file, paper;
  };
  const std::vector<Row> rows = {
      {"bunny/reconstruction/bun_zipper.ply", "bunny 121k: 1.8 / 13.8 / 0.04 / 2.9"},
      {"articulated/sumner_horse/horse_ref.obj", "horse 8k: 0.7 / 5.7 / 0.05 / 7.3"},
      {"articulated/tosca/cat0.off", "-"},
      {"articulated/tosca/wolf0.off", "-"},
      {"bunny/scans/bun045.ply", "-"},
  };
  std::printf(
      "| model | vertices | samples | read s | parameters s | sampling s | spin images s | Rabin s "
      "| min-hash s | write s | whole s | paper (samp. / spin / Rabin / min-hash) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const fixtures::ScratchDir scratch("shapeprint-table1");
  const std::string out = (scratch / "shape.fp").string();
  auto seconds_since = [](auto start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  for (const Row& row : rows) {
    // The whole fingerprint as the CLI computes it, from reading the file to writing the .fp.
    auto start = std::chrono::steady_clock::now();
    const Surface s = read_surface(dir + "/" + row.file);
    const double read = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const FingerprintParams p = resolve_parameters(ParameterRequest{}, bounding_box_diagonal(s));
    const double parameters = seconds_since(start);
    StageTimes t;
    const ShapeSignatures sig = compute_signatures(s, p, &t);
    const Fingerprint fp = make_fingerprint(sig, p, shape_name(row.file), &t);
    start = std::chrono::steady_clock::now();
    write_fingerprint(fp, out);
    const double write = seconds_since(start);
    std::printf("| %s | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.4f | %.3f | %.4f | %.3f | %s |\n",
                shape_name(row.file).c_str(), s.vertices.size(), sig.samples.size(), read,
                parameters, t.sampling, t.spin_images, t.rabin, t.min_hash, write,
                read + parameters + t.sampling + t.spin_images + t.rabin + t.min_hash + write,
                row.paper.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
