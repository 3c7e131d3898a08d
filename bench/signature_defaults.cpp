// Measures how the signature parameters trade robustness for specificity, to choose defaults.
// beta bins are 6 throughout. For each setting: resemblance (estimated, m = 1000) of the bunny to a
// moved + reordered copy, to a copy decimated to half its triangles, and to each of the 40 SHREC'07
// models scaled to the bunny's size (unrelated objects: the median and the maximum are printed).
// Prints a table.
//
//   build/bench/signature_defaults            (reads $SHAPEPRINT_DATA or ../shared/data)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "report_errors.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

int bench_main() {
  const std::string dir = fixtures::data_dir();
  if (dir.empty()) {
    std::fprintf(stderr, "shared data missing: set SHAPEPRINT_DATA\n");
    return 1;
  }
  const Surface mesh = read_surface(dir + "/bunny/reconstruction/bun_zipper.ply");
  const double diagonal = bounding_box_diagonal(mesh);
  const Surface moved =
      fixtures::shuffled(transformed(mesh, fixtures::random_rigid_motion(7, 0.5).matrix()), 11);
  const Surface half = fixtures::decimated(mesh, 0.5);
  std::vector<Surface> others;
  std::vector<std::string> other_names;
  for (const auto& entry :
       std::filesystem::directory_iterator(dir + "/retrieval/shrec07_watertight")) {
    if (entry.path().extension() != ".off") continue;
    Surface s = read_surface(entry.path().string());
    const double scale = diagonal / bounding_box_diagonal(s);
    for (auto& v : s.vertices) v *= scale;
    others.push_back(std::move(s));
    other_names.push_back(entry.path().stem().string());
  }

  struct Setting {
    double delta, rho;
    int alpha_bins, bits;
    double step;
    double normal_radius;  // fraction of rho; 0 = the default
  };
  const std::vector<Setting> settings = {
      {0.01, 0.06, 8, 2, 0.5, 0},    {0.01, 0.06, 4, 2, 1.0, 0},  {0.01, 0.1, 4, 2, 0.5, 0},
      {0.01, 0.15, 4, 2, 1.0, 0.25}, {0.01, 0.2, 4, 2, 1.0, 0},   {0.01, 0.2, 4, 2, 1.0, 0.25},
      {0.01, 0.2, 4, 2, 1.0, 0.35},  {0.01, 0.2, 4, 2, 1.0, 0.5}, {0.01, 0.2, 4, 3, 1.0, 0.35},
      {0.01, 0.25, 4, 2, 1.0, 0.25},
  };
  std::printf("%-6s %-5s %-6s %-4s %-5s %-5s | %-6s %-6s | %-8s %-8s %-6s %s\n", "delta", "rho",
              "a_bins", "bits", "step", "n_rad", "moved", "half", "oth_med", "oth_max", ">0.05",
              "worst");
  std::printf(
      "  (oth_*: the %zu SHREC models; '>0.05' counts those above 0.05, 'worst' names the max)\n",
      others.size());
  for (const Setting& s : settings) {
    ParameterRequest request;
    request.delta_fraction = s.delta;
    request.rho_fraction = s.rho;
    request.base.spin.alpha_bins = s.alpha_bins;
    request.base.spin.beta_bins = 6;
    request.base.spin.bits_per_bin = s.bits;
    request.base.spin.bin_step = s.step;
    if (s.normal_radius > 0) request.normal_radius = s.normal_radius * s.rho * diagonal;
    const FingerprintParams p = resolve_parameters(request, diagonal);
    const Fingerprint f = fingerprint_surface(mesh, p);
    std::vector<double> r_others;
    for (const Surface& o : others)
      r_others.push_back(estimate_resemblance(f, fingerprint_surface(o, p)).resemblance);
    const std::string worst =
        other_names[std::max_element(r_others.begin(), r_others.end()) - r_others.begin()];
    const std::size_t above =
        std::count_if(r_others.begin(), r_others.end(), [](double r) { return r > 0.05; });
    std::sort(r_others.begin(), r_others.end());
    std::printf("%-6.4f %-5.2f %-6d %-4d %-5.2f %-5.2f | %-6.3f %-6.3f | %-8.3f %-8.3f %-6zu %s\n",
                s.delta, s.rho, s.alpha_bins, s.bits, s.step,
                p.shingles.normal_radius / p.shingles.rho,
                estimate_resemblance(f, fingerprint_surface(moved, p)).resemblance,
                estimate_resemblance(f, fingerprint_surface(half, p)).resemblance,
                r_others[r_others.size() / 2], r_others.back(), above, worst.c_str());
    std::fflush(stdout);
  }
  return 0;
}

int main(int, char** argv) { return shapeprint::bench::report_errors(argv[0], bench_main); }
