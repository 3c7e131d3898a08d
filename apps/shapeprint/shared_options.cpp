#include "shared_options.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"
#include "shapeprint/util/progress.h"

namespace shapeprint::cli {

namespace {
// A single shape with more shingles than this takes long enough to deserve a progress bar.
constexpr std::size_t kLongShapeShingles = 50000;
std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g%%", 100 * fraction);
  return buffer;
}

}  // namespace

void add_shape_options(CLI::App& c, ShapeOptions& o) {
  FingerprintParams& b = o.request.base;
  c.add_option("--delta", o.request.delta,
               "sample spacing (length, file units); default " + percent(o.request.delta_fraction) +
                   " of the bounding-box diagonal")
      ->check(CLI::PositiveNumber);
  c.add_option("--rho", o.rhos,
               "shingle radius (length, file units); default " + percent(o.request.rho_fraction) +
                   " of the bounding-box diagonal. "
                   "Several values make a multi-scale fingerprint (one scale per radius)")
      ->expected(1, 16)
      ->check(CLI::PositiveNumber);
  c.add_option("--m", b.m, "fingerprint length (permutations)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c.add_option("--seed", b.seed, "random seed for sampling and permutations")
      ->capture_default_str();
  c.add_option("--sampler", o.sampler,
               "repulsion (Turk 1992) or poisson-disk (Open3D, meshes only)")
      ->capture_default_str()
      ->check(CLI::IsMember({"repulsion", "poisson-disk"}));
  c.add_option("--repulsion-iterations", b.sampling.repulsion_iterations,
               "particle repulsion steps")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c.add_option("--quadrature-spacing", o.request.quadrature_spacing,
               "spacing of the points spin images integrate over; default rho/25")
      ->check(CLI::PositiveNumber);
  c.add_option("--normal-radius", o.request.normal_radius,
               "radius of the smoothed sample normal; default rho/4")
      ->check(CLI::PositiveNumber);
  CLI::Option* alpha = c.add_option("--alpha-bins", b.spin.alpha_bins, "spin-image bins over alpha")
                           ->capture_default_str()
                           ->check(CLI::Range(1, 64));
  CLI::Option* beta = c.add_option("--beta-bins", b.spin.beta_bins, "spin-image bins over beta")
                          ->capture_default_str()
                          ->check(CLI::Range(1, 64));
  CLI::Option* bits =
      c.add_option("--bits-per-bin", b.spin.bits_per_bin, "quantised bits per spin-image bin")
          ->capture_default_str()
          ->check(CLI::Range(1, 16));
  c.add_option("--spin-beta", o.spin_beta,
               "spin-image beta: angle (the paper's <n, y/|y|>) or height (Johnson's <n, y>/rho)")
      ->check(CLI::IsMember({"angle", "height"}))
      ->capture_default_str();
  CLI::Option* step =
      c.add_option("--bin-step", b.spin.bin_step, "quantisation step in units of the mean bin mass")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
  c.add_option("--signature", o.signature_code,
               "signature code: quantised (bins quantised, exact) or sign-projections (LSH)")
      ->capture_default_str()
      ->check(CLI::IsMember({"quantised", "sign-projections"}));
  c.add_option("--projection-bits", b.signature.projection_bits,
               "bits per sign-projections signature")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  c.add_option("--rabin-bits", b.rabin.bits, "k, bits of each Rabin hash")
      ->capture_default_str()
      ->check(CLI::Range(8, 64));
  c.add_flag("--fragile", o.fragile,
             "authentication preset: 8 x 12 bins, 3 bits per bin, step 0.5, default rho 5% of the "
             "diagonal (see verify)")
      ->excludes(alpha)
      ->excludes(beta)
      ->excludes(bits)
      ->excludes(step);
  c.add_flag("--scans", o.scans,
             "range-scan preset: default delta 1.1% and rho 7.5% of the diagonal (chosen "
             "automatically when every input is a single-view cloud)");
  c.add_flag("--flip-normals", b.shingles.flip_normals,
             "flip normals before spin images (complement fingerprint)");
  c.add_option("--viewpoint", o.viewpoint,
               "scanner position x y z: point-cloud normals are oriented towards it")
      ->expected(3);
  c.add_option("-j,--jobs", o.jobs, "worker threads (0 = all cores)")->capture_default_str();
  c.add_flag("-q,--quiet", o.quiet, "no progress or parameter report on stderr");
  c.add_flag("--allow-large", o.allow_large,
             "fingerprint even when the estimated shingles, quadrature points, min-hash work or "
             "memory exceed the limits (1e7 shingles, 2e8 points, 1e11 steps, half the memory)");
}

ResourceLimits ShapeOptions::limits() const {
  return allow_large ? ResourceLimits::unlimited() : ResourceLimits{};
}

ParameterRequest ShapeOptions::effective_request() const {
  ParameterRequest r = request;
  r.base.sampling.method = sampler_from_string(sampler);
  r.base.signature.code = signature_code_from_string(signature_code);
  r.base.spin.beta = spin_beta_from_string(spin_beta);
  if (fragile) make_fragile(r);
  if (scans) make_scan_preset(r);
  return r;
}

std::vector<FingerprintParams> ShapeOptions::resolve(const std::vector<Surface>& surfaces) const {
  ParameterRequest r = effective_request();
  const bool all_scans =
      !surfaces.empty() &&
      std::all_of(surfaces.begin(), surfaces.end(), [](const Surface& s) { return s.single_view; });
  if (scan_defaults_for_scans && all_scans && !scans && !fragile && !r.delta && !r.rho &&
      rhos.empty()) {
    make_scan_preset(r);
    if (!quiet)
      std::fprintf(stderr,
                   "the inputs are range scans: defaults delta %g %%, rho %g %% of the reference "
                   "diagonal (the scan preset; give --delta/--rho for others)\n",
                   100 * r.delta_fraction, 100 * r.rho_fraction);
  }
  const double diagonal = reference_diagonal(surfaces);
  std::vector<FingerprintParams> scales = resolve_scales(r, rhos, diagonal);
  double smallest = diagonal;
  for (const Surface& s : surfaces) smallest = std::min(smallest, bounding_box_diagonal(s));
  if (!quiet && smallest * 10 < diagonal)
    std::fprintf(stderr,
                 "warning: shape sizes differ by %.0fx; delta and rho are shared absolute lengths, "
                 "so check that the files use the same units\n",
                 diagonal / smallest);
  if (!quiet) {
    std::string rho_list;
    for (const auto& p : scales)
      rho_list += (rho_list.empty() ? "" : ", ") + significant(p.shingles.rho);
    std::fprintf(stderr, "parameters: delta %.6g, rho %s (reference diagonal %.6g), m %d\n",
                 scales[0].sampling.delta, rho_list.c_str(), diagonal, scales[0].m);
  }
  return scales;
}

ReadOptions ShapeOptions::read_options() const {
  ReadOptions r;
  if (viewpoint.size() == 3)
    r.viewpoint = Eigen::Vector3d(viewpoint[0], viewpoint[1], viewpoint[2]);
  return r;
}

std::shared_ptr<void> limit_threads(int jobs) {
  if (jobs <= 0) return nullptr;
  return std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(jobs));
}

std::vector<Surface> read_surfaces(const std::vector<std::string>& paths,
                                   const ShapeOptions& options) {
  std::vector<std::size_t> kept;
  return read_surfaces(paths, options, nullptr, kept);
}

void SkippedInputs::add(const std::string& path, const std::string& reason) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++count_;
  // An InputError's message starts with its file already.
  const bool named = reason.rfind(path + ":", 0) == 0;
  std::fprintf(stderr, "skipped %s%s%s\n", named ? "" : path.c_str(), named ? "" : ": ",
               reason.c_str());
}

std::size_t SkippedInputs::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

void SkippedInputs::throw_if_any(std::size_t total) const {
  const std::size_t n = size();
  if (n > 0)
    throw std::runtime_error(std::to_string(n) + " of " + std::to_string(total) +
                             " inputs were skipped (named above)");
}

std::vector<Surface> read_surfaces(const std::vector<std::string>& paths,
                                   const ShapeOptions& options, SkippedInputs* skipped,
                                   std::vector<std::size_t>& kept) {
  std::vector<std::optional<Surface>> read(paths.size());
  ProgressBar progress("reading", paths.size(), !options.quiet && paths.size() > 1);
  const ReadOptions read_options = options.read_options();
  tbb::parallel_for(std::size_t{0}, paths.size(), [&](std::size_t i) {
    try {
      read[i] = read_surface(paths[i], read_options);
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->add(paths[i], e.what());
    }
    progress.advance();
  });
  progress.finish();
  std::vector<Surface> surfaces;
  kept.clear();
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (read[i]) surfaces.push_back(std::move(*read[i])), kept.push_back(i);
  return surfaces;
}

std::vector<std::vector<Fingerprint>> fingerprint_surfaces(
    const std::vector<Surface>& surfaces, const std::vector<FingerprintParams>& scales,
    const ResourceLimits& limits, bool show_progress, SkippedInputs* skipped) {
  std::vector<std::vector<Fingerprint>> out(surfaces.size(),
                                            std::vector<Fingerprint>(scales.size()));
  if (surfaces.size() == 1) {
    // One shape: progress over its shingles, shown only when there are many of them.
    // Checked before the bar is drawn, so that an absurd request does not show its count first.
    const ResourceEstimate estimate = estimate_resources(surfaces[0], scales[0]);
    require_within_limits(surfaces[0].name, estimate, scales[0], limits);
    const auto expected = static_cast<std::size_t>(estimate.samples) * scales.size();
    ProgressBar bar("shingles", expected, show_progress && expected > kLongShapeShingles);
    for (std::size_t s = 0; s < scales.size(); ++s)
      out[0][s] = fingerprint_surface(
          surfaces[0], scales[s], nullptr,
          [&](std::size_t done, std::size_t) { bar.advance(done); }, limits);
    return out;
  }
  ProgressBar progress("fingerprinting", surfaces.size(), show_progress);
  tbb::parallel_for(std::size_t{0}, surfaces.size(), [&](std::size_t i) {
    try {
      for (std::size_t s = 0; s < scales.size(); ++s)
        out[i][s] = fingerprint_surface(surfaces[i], scales[s], nullptr, {}, limits);
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->add(surfaces[i].name, e.what());
      out[i].clear();
    }
    progress.advance();
  });
  progress.finish();
  return out;
}

void print_json(const nlohmann::json& document) { std::cout << document.dump(2) << std::endl; }

}  // namespace shapeprint::cli
