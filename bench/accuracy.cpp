// The accuracy experiments of docs/accuracy.md: does resemblance track real shared geometry?
//  scans:        the bunny range scans and the full bunny (Figure 5): estimated and exact
//                resemblance against the true overlap from the ground-truth poses.
//  articulation: poses of articulated objects (Figure 6): resemblance against rho.
//  robustness:   a mesh against itself under motion, noise, remeshing and cropping.
// Prints markdown tables with a pass/fail line per target; writes heat maps into --out.
//
//   build/bench/accuracy [--out docs/accuracy] [--experiments scans,articulation,robustness]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <numeric>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/heatmap.h"
#include "shapeprint/util/statistics.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

struct Measured {
  std::string name;
  ShapeSignatures signatures;
  Fingerprint fingerprint;
};

Measured measure(const std::string& name, const Surface& surface, const FingerprintParams& p) {
  Measured m;
  m.name = name;
  m.signatures = compute_signatures(surface, p);
  m.fingerprint = make_fingerprint(m.signatures, p, name);
  return m;
}

double set_resemblance(const std::vector<Signature>& a, const std::vector<Signature>& b) {
  std::set<Signature> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  std::size_t common = 0;
  for (const auto& x : sa) common += sb.count(x);
  return static_cast<double>(common) / (sa.size() + sb.size() - common);
}

using Matrix = std::vector<std::vector<double>>;

void print_matrix(const char* title, const std::vector<std::string>& names, const Matrix& v) {
  std::printf("\n%s\n\n|        |", title);
  for (const auto& n : names) std::printf(" %s |", n.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < names.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::printf("| %s |", names[i].c_str());
    for (double x : v[i]) std::printf(" %.3f |", x);
    std::printf("\n");
  }
}

void pass_line(const char* target, bool pass, const std::string& figures) {
  std::printf("- %s %s: %s\n", pass ? "PASS" : "FAIL", target, figures.c_str());
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

// Figure 5 on the Stanford scans.
void scans_experiment(const std::string& data, const FingerprintParams& p, const std::string& out,
                      double overlap_radius_fraction) {
  const Surface full = read_surface(data + "/bunny/reconstruction/bun_zipper.ply");
  const double diagonal = bounding_box_diagonal(full);
  const double radius = overlap_radius_fraction * diagonal;
  std::vector<std::string> names;
  std::vector<std::vector<Eigen::Vector3d>> world;
  std::vector<Measured> measured;
  std::vector<Eigen::Vector3d> mesh_normals(full.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& f : full.triangles) {
    const Eigen::Vector3d n = (full.vertices[f[1]] - full.vertices[f[0]])
                                  .cross(full.vertices[f[2]] - full.vertices[f[0]]);
    for (int k = 0; k < 3; ++k) mesh_normals[f[k]] += n;
  }
  std::string orientation;
  for (auto& s : fixtures::bunny_scans(data)) {
    const Surface posed = fixtures::transformed(s.scan, s.to_world);
    orientation += format(" %.2f", fixtures::normal_agreement(posed, full.vertices, mesh_normals));
    names.push_back(s.name);
    world.push_back(fixtures::transformed(s.scan, s.to_world).vertices);
    measured.push_back(measure(s.name, s.scan, p));
  }
  names.push_back("bunny");
  world.push_back(full.vertices);
  measured.push_back(measure("bunny", full, p));

  const std::size_t n = names.size();
  Matrix estimate(n, std::vector<double>(n, 1.0)), exact = estimate, overlap = estimate;
  std::vector<double> est_pairs, exact_pairs, overlap_pairs, positives, negatives;
  std::string non_overlapping;
  std::vector<double> set_positives, set_negatives, set_pairs;
  double worst_error = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double e = estimate_resemblance(measured[i].fingerprint, measured[j].fingerprint)
                           .resemblance;
      const double x =
          exact_resemblance(measured[i].signatures.signatures, measured[j].signatures.signatures);
      const double o = std::min(fixtures::overlap_fraction(world[i], world[j], radius),
                                fixtures::overlap_fraction(world[j], world[i], radius));
      estimate[i][j] = estimate[j][i] = e;
      exact[i][j] = exact[j][i] = x;
      overlap[i][j] = overlap[j][i] = o;
      est_pairs.push_back(e);
      exact_pairs.push_back(x);
      overlap_pairs.push_back(o);
      worst_error = std::max(worst_error, std::abs(e - x));
      if (o >= 0.3) positives.push_back(e);
      if (o < 0.05) negatives.push_back(e);
      if (o < 0.05) non_overlapping += " " + names[i] + "/" + names[j] + format("(%.3f)", e);
      const double sr = set_resemblance(measured[i].signatures.signatures,
                                        measured[j].signatures.signatures);
      set_pairs.push_back(sr);
      if (o >= 0.3) set_positives.push_back(sr);
      if (o < 0.05) set_negatives.push_back(sr);
    }
  std::printf("\n## Partial scans (Figure 5)\n\n%zu shapes (the 10 scans and the full mesh), "
              "delta %.4g, rho %.4g, m %d; overlap radius %.4g (%.2f %% of the diagonal %.4g)\n",
              n, p.delta, p.rho, p.m, radius, 100 * overlap_radius_fraction, diagonal);
  std::printf("\nFraction of each scan's normals within 90 degrees of the mesh's (orientation "
              "check):%s\n", orientation.c_str());
  print_matrix("Estimated resemblance", names, estimate);
  print_matrix("Exact resemblance", names, exact);
  print_matrix("True overlap", names, overlap);
  std::printf("\n");
  const double auc = roc_auc(positives, negatives);
  pass_line("estimate within 0.05 of exact for every pair", worst_error <= 0.05,
            format("max |estimate - exact| = %.3f", worst_error));
  pass_line("ROC AUC >= 0.9 (overlap >= 0.3 vs < 0.05)", auc >= 0.9,
            format("AUC %.3f", auc) + " over " + std::to_string(positives.size()) +
                " positive and " + std::to_string(negatives.size()) + " negative pairs");
  std::printf("- Spearman(estimate, overlap) = %.3f; Spearman(exact, overlap) = %.3f\n",
              spearman_correlation(est_pairs, overlap_pairs),
              spearman_correlation(exact_pairs, overlap_pairs));
  std::printf("- non-overlapping pairs (estimate):%s\n", non_overlapping.c_str());
  std::printf("- distinct-code (set) resemblance: AUC %.3f, Spearman %.3f\n",
              roc_auc(set_positives, set_negatives), spearman_correlation(set_pairs, overlap_pairs));
  int partners_ok = 0;
  std::string partners;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    std::size_t best = i == 0 ? 1 : 0;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && estimate[i][j] > estimate[i][best]) best = j;
    const bool ok = overlap[i][best] >= 0.05;
    partners_ok += ok;
    partners += " " + names[i] + "->" + names[best] + format("(%.2f)", overlap[i][best]);
  }
  pass_line("every scan's best partner truly overlaps it (overlap >= 0.05)",
            partners_ok == static_cast<int>(n - 1),
            std::to_string(partners_ok) + "/" + std::to_string(n - 1) + ":" + partners);
  if (!out.empty()) {
    write_heatmap_png(out + "/scans_estimate.png", "estimated resemblance", names, estimate);
    write_heatmap_png(out + "/scans_exact.png", "exact resemblance", names, exact);
    write_heatmap_png(out + "/scans_overlap.png", "true overlap", names, overlap);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("shapeprint accuracy experiments");
  std::string out, experiments = "scans,articulation,robustness";
  double delta = 0.003, rho = 0.02, normal_radius = 0, overlap_radius = 0.005;
  FingerprintParams base;
  std::string code = to_string(base.signature_code);
  app.add_option("--out", out, "folder for the pictures (none when empty)");
  app.add_option("--experiments", experiments, "comma-separated: scans, articulation, robustness");
  app.add_option("--delta", delta, "scan experiment: delta (metres)");
  app.add_option("--rho", rho, "scan experiment: rho (metres)");
  app.add_option("--normal-radius", normal_radius, "0 = the default");
  app.add_option("--signature", code);
  app.add_option("--projection-bits", base.projection_bits);
  app.add_option("--alpha-bins", base.spin.alpha_bins);
  app.add_option("--beta-bins", base.spin.beta_bins);
  app.add_option("--bits-per-bin", base.spin.bits_per_bin);
  app.add_option("--bin-step", base.spin.bin_step);
  app.add_option("--overlap-radius", overlap_radius, "fraction of the diagonal");
  CLI11_PARSE(app, argc, argv);
  base.signature_code = signature_code_from_string(code);

  const std::string data = fixtures::data_dir();
  if (data.empty()) {
    std::fprintf(stderr, "shared data missing: set SHAPEPRINT_DATA\n");
    return 1;
  }
  if (!out.empty()) std::filesystem::create_directories(out);
  if (experiments.find("scans") != std::string::npos) {
    ParameterRequest r;
    r.base = base;
    r.delta = delta;
    r.rho = rho;
    if (normal_radius > 0) r.normal_radius = normal_radius;
    scans_experiment(data, resolve_parameters(r, 1.0), out, overlap_radius);
  }
}
