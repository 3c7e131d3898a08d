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
#include <numeric>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "report_errors.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/plot/heatmap.h"
#include "shapeprint/plot/line_plot.h"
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

/// A signature's bytes as a hashable key.
std::string key(const Signature& x) { return std::string(x.begin(), x.end()); }

std::vector<Signature> rare_only(const std::vector<Signature>& s, std::size_t max_count) {
  std::unordered_map<std::string, std::size_t> count;
  for (const auto& x : s) ++count[key(x)];
  std::vector<Signature> out;
  for (const auto& x : s)
    if (count[key(x)] <= max_count) out.push_back(x);
  return out;
}

double set_resemblance(const std::vector<Signature>& a, const std::vector<Signature>& b) {
  std::unordered_set<std::string> sa, sb;
  for (const auto& x : a) sa.insert(key(x));
  for (const auto& x : b) sb.insert(key(x));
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
  const std::vector<Eigen::Vector3d> mesh_normals = as_oriented_cloud(full).normals;
  std::string orientation;
  for (auto& s : fixtures::bunny_scans(data)) {
    const Surface posed = transformed(s.scan, s.to_world.matrix());
    orientation += format(" %.2f", fixtures::normal_agreement(posed, full.vertices, mesh_normals));
    names.push_back(s.name);
    world.push_back(posed.vertices);
    measured.push_back(measure(s.name, s.scan, p));
  }
  names.push_back("bunny");
  world.push_back(full.vertices);
  measured.push_back(measure("bunny", full, p));

  const std::size_t n = names.size();
  Matrix estimate(n, std::vector<double>(n, 1.0)), exact = estimate, overlap = estimate;
  std::vector<double> est_pairs, exact_pairs, overlap_pairs, positives, negatives;
  std::string non_overlapping;
  std::map<std::size_t, std::pair<std::vector<double>, std::vector<double>>> rare;
  std::vector<double> set_positives, set_negatives, set_pairs;
  double worst_error = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double e =
          estimate_resemblance(measured[i].fingerprint, measured[j].fingerprint).resemblance;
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
      const double sr =
          set_resemblance(measured[i].signatures.signatures, measured[j].signatures.signatures);
      set_pairs.push_back(sr);
      for (std::size_t t : {1, 2, 4}) {
        const double rr = exact_resemblance(rare_only(measured[i].signatures.signatures, t),
                                            rare_only(measured[j].signatures.signatures, t));
        if (o >= 0.3) rare[t].first.push_back(rr);
        if (o < 0.05) rare[t].second.push_back(rr);
      }
      if (o >= 0.3) set_positives.push_back(sr);
      if (o < 0.05) set_negatives.push_back(sr);
    }
  std::printf(
      "\n## Partial scans (Figure 5)\n\n%zu shapes (the 10 scans and the full mesh), "
      "delta %.4g, rho %.4g, m %d; overlap radius %.4g (%.2f %% of the diagonal %.4g)\n",
      n, p.sampling.delta, p.shingles.rho, p.m, radius, 100 * overlap_radius_fraction, diagonal);
  std::printf(
      "\nFraction of each scan's normals within 90 degrees of the mesh's (orientation "
      "check):%s\n",
      orientation.c_str());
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
  for (auto& [t, pn] : rare)
    std::printf(
        "- exact resemblance of signatures occurring <= %zu times in their shape: AUC %.3f\n", t,
        roc_auc(pn.first, pn.second));
  std::printf("- distinct-code (set) resemblance: AUC %.3f, Spearman %.3f\n",
              roc_auc(set_positives, set_negatives),
              spearman_correlation(set_pairs, overlap_pairs));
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

Surface scaled(Surface s, double factor) {
  for (auto& v : s.vertices) v *= factor;
  return s;
}

// Figure 6: poses of articulated objects, all scaled to a unit diagonal, against rho.
void articulation_experiment(const std::string& data, const FingerprintParams& base,
                             const std::vector<double>& rho_fractions, const std::string& out) {
  struct Object {
    std::string name;
    std::vector<std::string> files;
  };
  const std::vector<Object> objects = {
      {"horse",
       {"sumner_horse/horse_ref.obj", "sumner_horse/horse-01.obj", "sumner_horse/horse-02.obj",
        "sumner_horse/horse-03.obj"}},
      {"cat", {"tosca/cat0.off", "tosca/cat1.off"}},
      {"wolf", {"tosca/wolf0.off", "tosca/wolf1.off", "tosca/wolf2.off"}}};
  std::vector<std::pair<int, Surface>> poses;  // (object, pose scaled to unit diagonal)
  for (int o = 0; o < static_cast<int>(objects.size()); ++o) {
    double factor = 0;
    for (const auto& f : objects[o].files) {
      Surface s = read_surface(data + "/articulated/" + f);
      if (factor == 0) factor = 1.0 / bounding_box_diagonal(s);
      poses.emplace_back(o, scaled(std::move(s), factor));
    }
  }
  std::printf(
      "\n## Articulation (Figure 6)\n\nPoses of %zu objects (horse 4, cat 2, wolf 3), each "
      "object scaled to a unit bounding-box diagonal; delta %.3g; rho as a fraction of "
      "the diagonal. 'same' = the smallest resemblance between two poses of the object, "
      "'other' = the largest between one of its poses and any other object's pose.\n\n",
      objects.size(), base.sampling.delta);
  std::printf(
      "| rho | object | same (estimate) | same (exact) | other (estimate) | same / other |\n"
      "|---|---|---|---|---|---|\n");
  std::vector<PlotSeries> plot;
  for (const auto& o : objects) {
    const int colour = static_cast<int>(plot.size() / 2);
    plot.push_back({o.name + " poses, estimate", {}, {}, false, colour});
    plot.push_back({o.name + " poses, exact", {}, {}, true, colour});
  }
  plot.push_back({"any other object (max)", {}, {}, false, 6});
  const std::size_t n = poses.size();
  // Multi-scale: matches summed over all rho values (the mean of the per-scale estimates).
  std::vector<std::vector<double>> combined(n, std::vector<double>(n, 0.0));
  auto report = [&](const std::string& rho_label, const std::vector<std::vector<double>>& est,
                    const std::vector<std::vector<double>>* exact, double x) {
    double worst_ratio = 1e9, other_all = 0;
    for (int o = 0; o < static_cast<int>(objects.size()); ++o) {
      double same = 1, same_exact = 1, other = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
          if (i == j || poses[i].first != o) continue;
          if (poses[j].first == o) {
            same = std::min(same, est[i][j]);
            if (exact) same_exact = std::min(same_exact, (*exact)[i][j]);
          } else {
            other = std::max(other, est[i][j]);
          }
        }
      const double ratio = same / std::max(other, 1e-3);
      worst_ratio = std::min(worst_ratio, ratio);
      other_all = std::max(other_all, other);
      std::printf("| %s | %s | %.3f | %s | %.3f | %.1f |\n", rho_label.c_str(),
                  objects[o].name.c_str(), same, exact ? format("%.3f", same_exact).c_str() : "-",
                  other, ratio);
      if (exact) {
        plot[2 * o].x.push_back(x), plot[2 * o].y.push_back(same);
        plot[2 * o + 1].x.push_back(x), plot[2 * o + 1].y.push_back(same_exact);
      }
    }
    if (exact) plot.back().x.push_back(x), plot.back().y.push_back(other_all);
    return worst_ratio;
  };
  std::vector<double> ratios;
  for (double fraction : rho_fractions) {
    ParameterRequest r;
    r.base = base;
    r.delta = base.sampling.delta;
    r.rho = fraction;
    const FingerprintParams p = resolve_parameters(r, 1.0);
    std::vector<Measured> m;
    for (std::size_t i = 0; i < n; ++i) m.push_back(measure(std::to_string(i), poses[i].second, p));
    std::vector<std::vector<double>> est(n, std::vector<double>(n, 1.0)), exact = est;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        est[i][j] = est[j][i] =
            estimate_resemblance(m[i].fingerprint, m[j].fingerprint).resemblance;
        exact[i][j] = exact[j][i] =
            exact_resemblance(m[i].signatures.signatures, m[j].signatures.signatures);
      }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) combined[i][j] += est[i][j] / rho_fractions.size();
    ratios.push_back(report(format("%.2f", fraction), est, &exact, fraction));
  }
  const double multi = report("all (multi-scale)", combined, nullptr, 0);
  std::printf("\n");
  std::string per_rho;
  for (std::size_t k = 0; k < ratios.size(); ++k)
    per_rho += format(" rho %.2f: %.1f;", rho_fractions[k], ratios[k]);
  const double best = *std::max_element(ratios.begin(), ratios.end());
  pass_line("poses resemble each other >= 3x more than any other object (best single rho)",
            best >= 3, "worst object's ratio per rho:" + per_rho);
  pass_line("the same with the multi-scale fingerprint over all rho", multi >= 3,
            format("worst ratio %.1f", multi));
  if (!out.empty())
    write_line_plot_png(out + "/articulation.png", "resemblance of poses against rho",
                        "rho / bounding-box diagonal", "resemblance", plot);
}

// A mesh against modified copies of itself, and the floor of unrelated objects.
void robustness_experiment(const std::string& data, const FingerprintParams& base_request) {
  const Surface mesh = read_surface(data + "/bunny/reconstruction/bun_zipper.ply");
  const double diagonal = bounding_box_diagonal(mesh);
  ParameterRequest r;
  r.base = base_request;
  const FingerprintParams p = resolve_parameters(r, diagonal);
  const Measured original = measure("bunny", mesh, p);
  std::printf(
      "\n## Robustness\n\n`bun_zipper.ply` against modified copies; default delta "
      "%.4g and rho %.4g (1 %% and 25 %% of the diagonal %.4g); m %d.\n\n"
      "| condition | estimate | exact |\n|---|---|---|\n",
      p.sampling.delta, p.shingles.rho, diagonal, p.m);
  auto row = [&](const std::string& name, const Surface& s) {
    const Measured m = measure(name, s, p);
    const double e = estimate_resemblance(original.fingerprint, m.fingerprint).resemblance;
    std::printf("| %s | %.3f | %.3f |\n", name.c_str(), e,
                exact_resemblance(original.signatures.signatures, m.signatures.signatures));
    std::fflush(stdout);
    return e;
  };
  row("rigid motion + reordering",
      fixtures::shuffled(transformed(mesh, fixtures::random_rigid_motion(3, 0.3).matrix()), 4));
  std::map<double, double> noise;
  for (double level : {0.001, 0.005, 0.01})
    noise[level] = row(format("Gaussian noise %.1f %% of the diagonal", 100 * level),
                       fixtures::with_noise(mesh, level * diagonal, 9));
  row("decimated to 50 % of the triangles", fixtures::decimated(mesh, 0.5));
  row("decimated to 25 % of the triangles", fixtures::decimated(mesh, 0.25));
  row("bun_zipper_res2 (Stanford's own decimation, 16k triangles)",
      read_surface(data + "/bunny/reconstruction/bun_zipper_res2.ply"));
  row("cropped to 75 % of the area", fixtures::cropped(mesh, 0.75, Eigen::Vector3d(0, 1, 0)));
  row("cropped to 50 % of the area", fixtures::cropped(mesh, 0.5, Eigen::Vector3d(0, 1, 0)));
  std::vector<double> floor;
  for (const auto& entry :
       std::filesystem::directory_iterator(data + "/retrieval/shrec07_watertight")) {
    if (entry.path().extension() != ".off") continue;
    Surface s = read_surface(entry.path().string());
    s = scaled(std::move(s), diagonal / bounding_box_diagonal(s));
    floor.push_back(
        estimate_resemblance(original.fingerprint, fingerprint_surface(s, p)).resemblance);
  }
  std::sort(floor.begin(), floor.end());
  std::printf(
      "| floor: the 40 SHREC'07 models at the bunny's size (median / max) | %.3f / %.3f "
      "| - |\n\n",
      floor[floor.size() / 2], floor.back());
  pass_line("0.5 % noise stays clearly above the unrelated floor (>= 2x its maximum)",
            noise[0.005] >= 2 * floor.back(),
            format("0.5 %% noise %.3f vs floor max %.3f", noise[0.005], floor.back()));
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app("shapeprint accuracy experiments");
  std::string out, experiments = "scans,articulation,robustness";
  double delta = 0.003, rho = 0.02, normal_radius = 0, overlap_radius = 0.005;
  FingerprintParams base;
  std::string code = to_string(base.signature.code);
  app.add_option("--out", out, "folder for the pictures (none when empty)");
  app.add_option("--experiments", experiments, "comma-separated: scans, articulation, robustness");
  app.add_option("--delta", delta, "scan experiment: delta (metres)");
  app.add_option("--rho", rho, "scan experiment: rho (metres)");
  app.add_option("--normal-radius", normal_radius, "0 = the default");
  app.add_option("--signature", code);
  app.add_option("--projection-bits", base.signature.projection_bits);
  app.add_option("--alpha-bins", base.spin.alpha_bins);
  app.add_option("--beta-bins", base.spin.beta_bins);
  app.add_option("--bits-per-bin", base.spin.bits_per_bin);
  app.add_option("--bin-step", base.spin.bin_step);
  app.add_option("--overlap-radius", overlap_radius, "fraction of the diagonal");
  app.add_option("--seed", base.seed, "sampling and permutation seed (default 1)");
  std::vector<double> rho_fractions = {0.05, 0.1, 0.15, 0.2, 0.25};
  app.add_option("--rho-fractions", rho_fractions, "articulation: rho values (of the diagonal)");
  CLI11_PARSE(app, argc, argv);
  base.signature.code = signature_code_from_string(code);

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
    r.base.sampling.method = Sampler::Repulsion;  // what resolve_batch gives range scans
    if (normal_radius > 0) r.normal_radius = normal_radius;
    scans_experiment(data, resolve_parameters(r, 1.0), out, overlap_radius);
  }
  FingerprintParams relative = base;
  relative.sampling.delta = 0.01;  // of the unit diagonal
  if (experiments.find("articulation") != std::string::npos)
    articulation_experiment(data, relative, rho_fractions, out);
  if (experiments.find("robustness") != std::string::npos) robustness_experiment(data, base);
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
