// The paper's Table 1 for the shared meshes: seconds per stage of the fingerprint computation at
// m = 1000 (sampling, spin images, Rabin hashing, min-hash), next to the paper's figures (3 GHz
// Pentium 4), with reading the file, resolving the parameters and writing the .fp around them,
// and the time of one fingerprint comparison.
//
//   build/bench/table1 [--jobs N]      (reads $SHAPEPRINT_DATA or ../shared/data)
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint_file.h"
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
      "| model | vertices | samples | read s | parameters s | sampling s | spin images s | Rabin s "
      "| min-hash s | write s | whole s | paper (samp. / spin / Rabin / min-hash) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::string out =
      (std::filesystem::temp_directory_path() / "shapeprint_table1.fp").string();
  auto seconds_since = [](auto start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Fingerprint last;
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
    last = make_fingerprint(sig, p, shape_name(row.file), &t);
    start = std::chrono::steady_clock::now();
    write_fingerprint(last, out);
    const double write = seconds_since(start);
    std::printf("| %s | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.4f | %.3f | %.4f | %.3f | %s |\n",
                shape_name(row.file).c_str(), s.vertices.size(), sig.samples.size(), read,
                parameters, t.sampling, t.spin_images, t.rabin, t.min_hash, write,
                read + parameters + t.sampling + t.spin_images + t.rabin + t.min_hash + write,
                row.paper.c_str());
  }
  std::filesystem::remove(out);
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
