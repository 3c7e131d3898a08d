#include "shared_options.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>

#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

namespace shapeprint::cli {

namespace {
std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g%%", 100 * fraction);
  return buffer;
}

/// Checks that `text` is a finite number and that `accept` holds; else the message.
CLI::Validator number_check(std::function<bool(double)> accept, const std::string& bound,
                            const std::string& name) {
  return CLI::Validator(
      [accept, bound](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x))
          return "took '" + text + "', which is not a number" +
                 (std::filesystem::exists(text) ? " but a file" : "");
        if (!accept(x)) return "must be " + bound + ", not " + text;
        return {};
      },
      bound, name);
}

}  // namespace

CLI::Validator positive() {
  return number_check([](double x) { return x > 0; }, "> 0", "POSITIVE");
}

CLI::Validator non_negative() {
  return number_check([](double x) { return x >= 0; }, ">= 0", "NON-NEGATIVE");
}

CLI::Validator within(double low, double high) {
  const std::string bound = "in [" + significant(low) + ", " + significant(high) + "]";
  return number_check([=](double x) { return x >= low && x <= high; }, bound, "RANGE");
}

void add_shape_options(CLI::App& c, ShapeOptions& o) {
  ParameterRequest& request = o.batch.request;
  FingerprintParams& b = request.base;
  c.add_option("--delta", request.delta,
               "sample spacing (length, file units); default " + percent(request.delta_fraction) +
                   " of the bounding-box diagonal")
      ->check(positive());
  // One value per flag (repeat it or separate by commas), so that the inputs after it stay
  // inputs.
  c.add_option("--rho", o.batch.rhos,
               "shingle radius (length, file units); default " + percent(request.rho_fraction) +
                   " of the bounding-box diagonal. Several (--rho 0.01,0.02 or --rho 0.01 "
                   "--rho 0.02) make a multi-scale fingerprint (one scale per radius)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',')
      ->check(positive());
  c.add_option("--m", b.m, "fingerprint length (permutations)")
      ->capture_default_str()
      ->check(positive());
  c.add_option("--seed", b.seed, "random seed for sampling and permutations")
      ->capture_default_str();
  c.add_option("--sampler", o.sampler,
               "hard-core (thinned random placement: a re-saved moved copy keeps its samples; the "
               "default for whole shapes), repulsion (Turk 1992; the default of the scan, align "
               "and fragments presets, and without steps of --fragile) or poisson-disk (Open3D, "
               "meshes only)")
      ->check(CLI::IsMember({"repulsion", "poisson-disk", "hard-core"}));
  CLI::Option* repulsion = c.add_option("--repulsion-iterations", b.sampling.repulsion_iterations,
                                        "particle repulsion steps")
                               ->capture_default_str()
                               ->check(non_negative());
  c.add_option("--quadrature-spacing", request.quadrature_spacing,
               "spacing of the points spin images integrate over; default rho/25")
      ->check(positive());
  c.add_option("--normal-radius", request.normal_radius,
               "radius of the smoothed sample normal; default rho/4")
      ->check(positive());
  CLI::Option* alpha = c.add_option("--alpha-bins", b.spin.alpha_bins, "spin-image bins over alpha")
                           ->capture_default_str()
                           ->check(within(1, 64));
  CLI::Option* beta = c.add_option("--beta-bins", b.spin.beta_bins, "spin-image bins over beta")
                          ->capture_default_str()
                          ->check(within(1, 64));
  CLI::Option* bits =
      c.add_option("--bits-per-bin", b.spin.bits_per_bin, "quantised bits per spin-image bin")
          ->capture_default_str()
          ->check(within(1, 16));
  c.add_option("--spin-beta", o.spin_beta,
               "spin-image beta: angle (the paper's <n, y/|y|>) or height (Johnson's <n, y>/rho)")
      ->check(CLI::IsMember({"angle", "height"}))
      ->capture_default_str();
  CLI::Option* step =
      c.add_option("--bin-step", b.spin.bin_step, "quantisation step in units of the mean bin mass")
          ->capture_default_str()
          ->check(positive());
  c.add_option("--signature", o.signature_code,
               "signature code: quantised (bins quantised, exact) or sign-projections (LSH)")
      ->capture_default_str()
      ->check(CLI::IsMember({"quantised", "sign-projections"}));
  c.add_option("--projection-bits", b.signature.projection_bits,
               "bits per sign-projections signature")
      ->capture_default_str()
      ->check(within(1, 64));
  c.add_option("--rabin-bits", b.rabin.bits, "k, bits of each Rabin hash")
      ->capture_default_str()
      ->check(within(8, 64));
  c.add_flag("--fragile", o.batch.fragile,
             "authentication preset: 8 x 12 bins, 3 bits per bin, step 0.5, no repulsion steps, "
             "default rho 5% of the diagonal (see verify)")
      ->excludes(repulsion)
      ->excludes(alpha)
      ->excludes(beta)
      ->excludes(bits)
      ->excludes(step);
  c.add_flag("--scans", o.batch.scans,
             "range-scan preset: default delta 1.1% and rho 7.5% of the diagonal (chosen "
             "automatically when every input is a single-view cloud)");
  c.add_flag("--flip-normals", b.shingles.flip_normals,
             "flip normals before spin images (complement fingerprint)");
  add_viewpoint_option(c, o.viewpoint);
  add_jobs_option(c, o.jobs);
  c.add_flag("-q,--quiet", o.quiet, "no progress or parameter report on stderr");
  c.add_flag("--allow-large", o.allow_large,
             "fingerprint even when the estimated shingles, quadrature points, min-hash work or "
             "memory exceed the limits (1e7 shingles, 2e8 points, 1e11 steps, half the memory)");
}

void add_jobs_option(CLI::App& c, int& jobs) {
  c.add_option("-j,--jobs", jobs, "worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(non_negative());
}

void add_viewpoint_option(CLI::App& c, std::vector<double>& viewpoint) {
  c.add_option("--viewpoint", viewpoint,
               "scanner position x y z: point-cloud normals are oriented towards it")
      ->expected(3);
}

ReadOptions read_options_for(const std::vector<double>& viewpoint) {
  ReadOptions r;
  if (viewpoint.size() == 3)
    r.viewpoint = Eigen::Vector3d(viewpoint[0], viewpoint[1], viewpoint[2]);
  return r;
}

BatchOptions ShapeOptions::batch_options() const {
  BatchOptions b = batch;
  if (!sampler.empty()) b.request.sampler = sampler_from_string(sampler);
  b.request.base.signature.code = signature_code_from_string(signature_code);
  b.request.base.spin.beta = spin_beta_from_string(spin_beta);
  b.limits = allow_large ? ResourceLimits::unlimited() : ResourceLimits{};
  return b;
}

ReadOptions ShapeOptions::read_options() const { return read_options_for(viewpoint); }

void ShapeOptions::report(const BatchParameters& p) const {
  if (quiet) return;
  if (!p.taken_from.empty()) {
    std::fprintf(stderr, "parameters of %s: delta %.6g, rho %.6g, m %d (the shapes get them)\n",
                 p.taken_from.c_str(), p.scales[0].sampling.delta, p.scales[0].shingles.rho,
                 p.scales[0].m);
    return;
  }
  if (p.chose_scan_preset)
    std::fprintf(stderr,
                 "the inputs are range scans: defaults delta %g %%, rho %g %% of the reference "
                 "diagonal (the scan preset; give --delta/--rho for others)\n",
                 100 * p.effective.delta_fraction, 100 * p.effective.rho_fraction);
  if (p.size_ratio > 10)
    std::fprintf(stderr,
                 "warning: shape sizes differ by %.0fx; delta and rho are shared absolute lengths, "
                 "so check that the files use the same units\n",
                 p.size_ratio);
  std::string rho_list;
  for (const auto& scale : p.scales)
    rho_list += (rho_list.empty() ? "" : ", ") + significant(scale.shingles.rho);
  std::fprintf(stderr, "parameters: delta %.6g, rho %s (reference diagonal %.6g), m %d\n",
               p.scales[0].sampling.delta, rho_list.c_str(), p.reference_diagonal, p.scales[0].m);
}

std::vector<FingerprintParams> ShapeOptions::resolve(const std::vector<Surface>& surfaces) const {
  const BatchParameters p = resolve_batch(surfaces, batch_options());
  report(p);
  return p.scales;
}

std::shared_ptr<void> limit_threads(int jobs) {
  if (jobs <= 0) return nullptr;
  return std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(jobs));
}

SkippedInputs skipped_on_stderr() {
  return SkippedInputs([](const std::string& path, const std::string& reason) {
    std::fprintf(stderr, "skipped %s%s%s\n", path.c_str(), path.empty() ? "" : ": ",
                 reason.c_str());
  });
}

void prepare_output_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(dir, "cannot create the output folder: " + ec.message(),
                     ErrorKind::UnreadableFile);
  const std::filesystem::path probe =
      std::filesystem::path(dir) / (".shapeprint-write-test-" + std::to_string(getpid()));
  if (!std::ofstream(probe))
    throw InputError(dir, std::string("cannot write in the output folder: ") + std::strerror(errno),
                     ErrorKind::UnreadableFile);
  std::filesystem::remove(probe, ec);
}

void print_json(const nlohmann::json& document) { std::cout << document.dump(2) << std::endl; }

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

}  // namespace shapeprint::cli
