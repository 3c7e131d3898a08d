#include "shapeprint/applications/fingerprint_batch.h"

#include <algorithm>

#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/util/parallel.h"
#include "shapeprint/util/progress.h"

namespace shapeprint {
namespace {
// A single shape with more shingles than this takes long enough to deserve a progress bar.
constexpr std::size_t kLongShapeShingles = 50000;
}  // namespace

ParameterRequest effective_request(const BatchOptions& options) {
  ParameterRequest r = options.request;
  if (options.fragile) make_fragile(r);
  if (options.scans) make_scan_preset(r);
  return r;
}

BatchParameters resolve_batch(const std::vector<Surface>& surfaces, const BatchOptions& options) {
  if (surfaces.empty()) throw std::invalid_argument("a batch needs at least one shape");
  BatchParameters out;
  out.effective = effective_request(options);
  const bool all_scans =
      std::all_of(surfaces.begin(), surfaces.end(), [](const Surface& s) { return s.single_view; });
  if (options.auto_scan_preset && all_scans && !options.scans && !options.fragile &&
      !out.effective.delta && !out.effective.rho && options.rhos.empty()) {
    make_scan_preset(out.effective);
    out.chose_scan_preset = true;
  }
  // Range scans keep the sampler the scan presets use even when lengths are given: the
  // partial-overlap figures were measured with it (docs/accuracy.md).
  if (all_scans && !options.fragile) out.effective.base.sampling.method = Sampler::Repulsion;
  out.reference_diagonal = reference_diagonal(surfaces);
  out.scales = resolve_scales(out.effective, options.rhos, out.reference_diagonal);
  double smallest = out.reference_diagonal;
  for (const Surface& s : surfaces) smallest = std::min(smallest, bounding_box_diagonal(s));
  out.size_ratio = out.reference_diagonal / smallest;
  return out;
}

SkippedInputs::SkippedInputs(Report report) : report_(std::move(report)) {}

void SkippedInputs::add(const std::string& path, const std::exception& error) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++count_;
  if (!report_) return;
  // An InputError about this very file starts its message with the file already.
  const auto* input = dynamic_cast<const InputError*>(&error);
  const bool named = input && input->file() == path;
  report_(named ? "" : path, error.what());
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

std::vector<Surface> read_surfaces(const std::vector<std::string>& paths, const ReadOptions& read,
                                   bool show_progress, SkippedInputs* skipped,
                                   std::vector<std::size_t>& kept) {
  std::vector<std::optional<Surface>> surfaces(paths.size());
  ProgressBar progress("reading", paths.size(), show_progress && paths.size() > 1);
  parallel_for_first_error(paths.size(), [&](std::size_t i) {
    try {
      surfaces[i] = read_surface(paths[i], read);
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->add(paths[i], e);
    }
    progress.advance();
  });
  progress.finish();
  std::vector<Surface> out;
  kept.clear();
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (surfaces[i]) out.push_back(std::move(*surfaces[i])), kept.push_back(i);
  return out;
}

std::vector<Surface> read_surfaces(const std::vector<std::string>& paths, const ReadOptions& read,
                                   bool show_progress) {
  std::vector<std::size_t> kept;
  return read_surfaces(paths, read, show_progress, nullptr, kept);
}

std::vector<std::vector<Fingerprint>> fingerprint_surfaces(
    const std::vector<Surface>& surfaces, const std::vector<FingerprintParams>& scales,
    const ResourceLimits& limits, bool show_progress, SkippedInputs* skipped) {
  std::vector<std::vector<Fingerprint>> out(surfaces.size(),
                                            std::vector<Fingerprint>(scales.size()));
  if (surfaces.size() == 1) {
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
  parallel_for_first_error(surfaces.size(), [&](std::size_t i) {
    try {
      for (std::size_t s = 0; s < scales.size(); ++s)
        out[i][s] = fingerprint_surface(surfaces[i], scales[s], nullptr, {}, limits);
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->add(surfaces[i].name, e);
      out[i].clear();
    }
    progress.advance();
  });
  progress.finish();
  return out;
}

namespace {

/// Reads `paths` and fingerprints the surfaces read with the parameters `parameters_for` gives
/// them, which `on_parameters` (if set) sees first. Skipped inputs keep their slot, empty.
std::vector<BatchInput> read_and_fingerprint(
    const std::vector<std::string>& paths, const ReadOptions& read, const ResourceLimits& limits,
    bool show_progress, SkippedInputs* skipped,
    const std::function<BatchParameters(const std::vector<Surface>&)>& parameters_for,
    const std::function<void(const BatchParameters&)>& on_parameters) {
  std::vector<BatchInput> out(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) out[i].path = paths[i];
  std::vector<std::size_t> kept;
  std::vector<Surface> surfaces = read_surfaces(paths, read, show_progress, skipped, kept);
  if (surfaces.empty()) return out;
  const BatchParameters parameters = parameters_for(surfaces);
  if (on_parameters) on_parameters(parameters);
  std::vector<std::vector<Fingerprint>> made =
      fingerprint_surfaces(surfaces, parameters.scales, limits, show_progress, skipped);
  for (std::size_t k = 0; k < made.size(); ++k) {
    out[kept[k]].scales = std::move(made[k]);
    out[kept[k]].surface = std::move(surfaces[k]);
  }
  return out;
}

}  // namespace

std::vector<BatchInput> fingerprint_shapes(
    const std::vector<std::string>& paths, const BatchOptions& options, const ReadOptions& read,
    bool show_progress, SkippedInputs* skipped,
    const std::function<void(const BatchParameters&)>& on_parameters) {
  return read_and_fingerprint(
      paths, read, options.limits, show_progress, skipped,
      [&](const std::vector<Surface>& surfaces) { return resolve_batch(surfaces, options); },
      on_parameters);
}

std::vector<BatchInput> fingerprint_inputs(
    const std::vector<std::string>& paths, const BatchOptions& options, const ReadOptions& read,
    bool show_progress, SkippedInputs* skipped,
    const std::function<void(const BatchParameters&)>& on_parameters) {
  std::vector<BatchInput> out(paths.size());
  std::vector<std::string> shape_paths;
  std::vector<std::size_t> shape_slots;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    out[i].path = paths[i];
    if (!is_fingerprint_file(paths[i])) {
      shape_paths.push_back(paths[i]);
      shape_slots.push_back(i);
      continue;
    }
    try {
      out[i].scales = read_fingerprint_scales(paths[i]);
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->add(paths[i], e);
    }
  }
  if (shape_paths.empty()) return out;
  const auto first_fp = std::find_if(out.begin(), out.end(),
                                     [](const BatchInput& input) { return !input.scales.empty(); });
  // With a .fp file among the inputs, parameters resolved from the shapes would differ from its
  // (its shape's size set them), and the comparison would then refuse: the shapes take its.
  auto parameters_for = [&](const std::vector<Surface>& surfaces) {
    if (first_fp == out.end()) return resolve_batch(surfaces, options);
    BatchParameters fixed;
    fixed.taken_from = first_fp->path;
    for (const Fingerprint& scale : first_fp->scales) fixed.scales.push_back(scale.params);
    return fixed;
  };
  std::vector<BatchInput> shapes = read_and_fingerprint(
      shape_paths, read, options.limits, show_progress, skipped, parameters_for, on_parameters);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    // ... and its entry form, so that a compact .fp meets them.
    if (first_fp != out.end())
      for (std::size_t s = 0; s < shapes[k].scales.size(); ++s)
        shapes[k].scales[s] = in_entry_form(shapes[k].scales[s], entry_form(first_fp->scales[s]));
    out[shape_slots[k]] = std::move(shapes[k]);
  }
  return out;
}

}  // namespace shapeprint
