// The paper's Table 1 for the shared meshes: seconds per stage of the fingerprint computation at
// m = 1000 (sampling, spin images, Rabin hashing, min-hash), next to the paper's figures (3 GHz
// Pentium 4), and the time of one fingerprint comparison.
//
//   build/bench/table1 [--jobs N]      (reads $SHAPEPRINT_DATA or ../shared/data)
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

int main(int argc, char** argv) {
  std::unique_ptr<tbb::global_control> threads;
  if (argc == 3 && std::strcmp(argv[1], "--jobs") == 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    std::stoi(argv[2]));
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
      "| model | vertices | samples | sampling s | spin images s | Rabin s | min-hash s | "
      "total s | paper (samp. / spin / Rabin / min-hash) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  Fingerprint last;
  for (const Row& row : rows) {
    const Surface s = read_surface(dir + "/" + row.file);
    const FingerprintParams p = resolve_parameters(ParameterRequest{}, bounding_box_diagonal(s));
    StageTimes t;
    const ShapeSignatures sig = compute_signatures(s, p, &t);
    last = make_fingerprint(sig, p, shape_name(row.file), &t);
    std::printf("| %s | %zu | %zu | %.3f | %.3f | %.4f | %.3f | %.3f | %s |\n",
                shape_name(row.file).c_str(), s.vertices.size(), sig.samples.size(), t.sampling,
                t.spin_images, t.rabin, t.min_hash,
                t.sampling + t.spin_images + t.rabin + t.min_hash, row.paper.c_str());
  }
  // One comparison, against itself and against a copy in which no entry agrees.
  Fingerprint other = last;
  for (auto& e : other.entries) e.occurrence += 1;
  const int repeats = 200000;
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i)
    sink += estimate_resemblance(last, i % 2 ? other : last).resemblance;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "\none comparison (m = %d): %.2f microseconds (mean of %d; paper: ~15 ms per query)"
      " [checksum %.1f]\n",
      last.params.m, 1e6 * seconds / repeats, repeats, sink);
}
