// Measures how spin-image quantisation trades robustness for specificity, to choose defaults:
// resemblance of a mesh to a moved+reordered copy, to a copy decimated to half its triangles,
// and to an unrelated object, for several (bins, bits, step) settings. Prints a table.
//
//   build/bench/signature_defaults [mesh] [other mesh]
#include <cstdio>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

int main(int argc, char** argv) {
  const std::string dir = fixtures::data_dir();
  const std::string mesh_path =
      argc > 1 ? argv[1] : dir + "/bunny/reconstruction/bun_zipper.ply";
  const std::string other_path =
      argc > 2 ? argv[2] : dir + "/retrieval/shrec07_watertight/teddy_162.off";
  const Surface mesh = read_surface(mesh_path);
  const Surface moved = fixtures::shuffled(
      fixtures::transformed(mesh, fixtures::random_rigid_motion(7, 0.5)), 11);
  const Surface half = fixtures::decimated(mesh, 0.5);
  Surface other = read_surface(other_path);
  // Scale the unrelated object to the same diagonal so absolute parameters mean the same thing.
  const double scale = bounding_box_diagonal(mesh) / bounding_box_diagonal(other);
  for (auto& v : other.vertices) v *= scale;

  struct Setting {
    int bins, bits;
    double step, rho_fraction, delta_fraction;
  };
  std::vector<Setting> settings;
  for (double delta : {0.005})
    for (double rho : {0.06, 0.1})
      for (int bins : {4, 6})
        for (int bits : {2, 3})
          for (double step : {0.5, 1.0}) settings.push_back({bins, bits, step, rho, delta});

  std::printf("%-6s %-6s %-5s %-5s %-5s | %-8s %-8s %-8s | %-8s %-8s %-8s\n", "delta", "rho", "bins", "bits",
              "step", "moved", "half", "other", "x_moved", "x_half", "x_other");
  for (const Setting& s : settings) {
    ParameterRequest request;
    request.rho_fraction = s.rho_fraction;
    request.delta_fraction = s.delta_fraction;
    request.base.spin.alpha_bins = request.base.spin.beta_bins = s.bins;
    request.base.spin.bits_per_bin = s.bits;
    request.base.spin.bin_step = s.step;
    const FingerprintParams p = resolve_parameters(request, bounding_box_diagonal(mesh));
    const ShapeSignatures a = compute_signatures(mesh, p);
    const ShapeSignatures b = compute_signatures(moved, p);
    const ShapeSignatures c = compute_signatures(half, p);
    const ShapeSignatures d = compute_signatures(other, p);
    const Fingerprint fa = make_fingerprint(a, p, "a"), fb = make_fingerprint(b, p, "b"),
                      fc = make_fingerprint(c, p, "c"), fd = make_fingerprint(d, p, "d");
    std::printf("%-6.4f %-6.2f %-5d %-5d %-5.1f | %-8.3f %-8.3f %-8.3f | %-8.3f %-8.3f %-8.3f\n",
                s.delta_fraction, s.rho_fraction, s.bins, s.bits, s.step,
                estimate_resemblance(fa, fb).resemblance, estimate_resemblance(fa, fc).resemblance,
                estimate_resemblance(fa, fd).resemblance,
                exact_resemblance(a.signatures, b.signatures),
                exact_resemblance(a.signatures, c.signatures),
                exact_resemblance(a.signatures, d.signatures));
    std::fflush(stdout);
  }
}
