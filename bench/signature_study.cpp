// How often do corresponding shingles of two overlapping bunny scans share a signature code, and
// how often do unrelated ones? For each sample of scan A, its corresponding sample is the nearest
// sample of scan B in the ground-truth frame (kept when closer than delta/2); unrelated pairs are
// random pairs of samples more than rho apart. Prints, per setting, the median angle between the
// centred spin images of both kinds of pairs and the code-match rates P_corr and P_rand (their
// ratio is what lets resemblance separate overlapping from non-overlapping scans).
//
//   build/bench/signature_study [--delta 0.003] [--rho 0.02] [--pairs bun000:bun045,...]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "report_errors.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

double angle(const std::vector<double>& a, const std::vector<double>& b, bool root) {
  const double mean_a = 1.0 / a.size(), mean_b = 1.0 / b.size();
  double dot = 0, na = 0, nb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = root ? std::sqrt(a[i]) : a[i] - mean_a;
    const double y = root ? std::sqrt(b[i]) : b[i] - mean_b;
    dot += x * y, na += x * x, nb += y * y;
  }
  return std::acos(std::clamp(dot / std::sqrt(na * nb + 1e-300), -1.0, 1.0)) * 180 / M_PI;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app("signature code match rates on corresponding bunny-scan shingles");
  double delta = 0.003, rho = 0.02;
  std::vector<int> bins = {8};
  std::vector<int> bits = {8, 12, 16, 20, 24};
  app.add_option("--delta", delta);
  app.add_option("--rho", rho);
  app.add_option("--bins", bins, "alpha = beta bins to try");
  app.add_option("--bits", bits, "projection bits to try");
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing\n"), 1;
  std::map<std::string, fixtures::PosedScan> scans;
  for (auto& s : fixtures::bunny_scans(data)) scans[s.name] = s;
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"bun000", "bun045"}, {"bun045", "bun090"}, {"bun000", "bun315"}, {"bun180", "bun270"}};

  std::printf("%-5s %-5s | %-9s %-9s | %-9s %-9s | bits: P_corr / P_rand\n", "bins", "pairs",
              "ang_corr", "ang_rand", "sqrt_corr", "sqrt_rand");
  for (int b : bins) {
    ParameterRequest r;
    r.delta = delta;
    r.rho = rho;
    r.base.spin.alpha_bins = b;
    r.base.spin.beta_bins = b;
    r.base.signature.code = SignatureCode::SignProjections;
    const FingerprintParams p = resolve_parameters(r, 1.0);
    std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>> corr, rand;
    std::map<std::string, ShapeSignatures> sig;
    for (const auto& [name, s] : scans) sig[name] = compute_signatures(s.scan, p);
    std::mt19937_64 rng(5);
    for (const auto& [na, nb] : pairs) {
      const ShapeSignatures &A = sig[na], &B = sig[nb];
      std::vector<Eigen::Vector3d> pa, pb;
      for (auto& x : A.samples) pa.push_back(scans[na].to_world * x.position);
      for (auto& x : B.samples) pb.push_back(scans[nb].to_world * x.position);
      for (std::size_t i = 0; i < pa.size(); ++i) {
        std::size_t best = 0;
        for (std::size_t j = 1; j < pb.size(); ++j)
          if ((pb[j] - pa[i]).squaredNorm() < (pb[best] - pa[i]).squaredNorm()) best = j;
        if ((pb[best] - pa[i]).norm() < 0.5 * delta)
          corr.push_back({&A.images[i], &B.images[best]});
        const std::size_t j = rng() % pb.size();
        if ((pb[j] - pa[i]).norm() > rho) rand.push_back({&A.images[i], &B.images[j]});
      }
    }
    std::vector<double> ac, ar, sc, sr;
    for (auto& [x, y] : corr) ac.push_back(angle(*x, *y, false)), sc.push_back(angle(*x, *y, true));
    for (auto& [x, y] : rand) ar.push_back(angle(*x, *y, false)), sr.push_back(angle(*x, *y, true));
    std::printf("%-5d %zu/%zu | %-9.1f %-9.1f | %-9.1f %-9.1f |", b, corr.size(), rand.size(),
                median(ac), median(ar), median(sc), median(sr));
    for (int k : bits) {
      const SignProjections code(b * b, k, p.seed);
      auto rate = [&](const auto& list) {
        std::size_t same = 0;
        for (auto& [x, y] : list) same += code(*x) == code(*y);
        return static_cast<double>(same) / list.size();
      };
      std::printf(" %d: %.3f/%.4f", k, rate(corr), rate(rand));
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
