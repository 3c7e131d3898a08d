// Fingerprinting a batch of inputs with shared parameters, as every front end does it: reading in
// parallel, the preset rule, one set of absolute lengths for all shapes, .fp files taken as they
// are, and bad inputs either stopping the batch or set aside with their reason.
#pragma once

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/pipeline/resource_limits.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

/// What a batch asks for; the fields not given default to fractions of the largest shape's
/// diagonal (reference_diagonal).
struct BatchOptions {
  /// Lengths and stage parameters; a command's own preset (make_alignment_preset, ...) is applied
  /// to it before.
  ParameterRequest request;
  std::vector<double> rhos;  ///< several shingle radii: a multi-scale fingerprint; empty: one
  bool fragile = false;      ///< the authentication preset (make_fragile)
  bool scans = false;        ///< the range-scan preset (make_scan_preset)
  /// Choose the range-scan preset when every input is a single-view cloud and no length, preset
  /// or radius was given; off where a command has a preset of its own (align, fragments).
  bool auto_scan_preset = true;
  ResourceLimits limits;  ///< per shape; ResourceLimits::unlimited() lets everything through
};

/// The parameters a batch resolved to, and what a front end may tell the user about them.
struct BatchParameters {
  std::vector<FingerprintParams> scales;  ///< one per shingle radius, every other field shared
  double reference_diagonal = 0.0;        ///< what relative lengths refer to
  /// The scan preset was chosen because every input is a single-view cloud (the request's
  /// delta_fraction and rho_fraction of `effective` are its defaults).
  bool chose_scan_preset = false;
  ParameterRequest effective;  ///< the request with every preset applied
  /// Largest over smallest bounding-box diagonal: shared absolute lengths fit shapes whose sizes
  /// differ by 10x or more badly, which usually means the files use different units.
  double size_ratio = 1.0;
  /// The .fp file whose parameters the shapes were given instead (empty: resolved from the
  /// request).
  std::string taken_from;
};

/// Applies the presets of `options` to its request (no preset chosen from the inputs yet).
ParameterRequest effective_request(const BatchOptions& options);

/// Resolves `options` against `surfaces` (at least one); when every surface is a range scan the
/// sampler is repulsion (the scan presets'), unless the request names one. Throws
/// std::invalid_argument for lengths out of range.
BatchParameters resolve_batch(const std::vector<Surface>& surfaces, const BatchOptions& options);

/// Inputs a batch left out: each named with its reason, through `report` (e.g. a line on stderr)
/// as it is found; safe to call from worker threads.
class SkippedInputs {
 public:
  using Report = std::function<void(const std::string& path, const std::string& reason)>;
  explicit SkippedInputs(Report report = {});
  /// Records `path` with the error that stopped it (its message names the file when it is an
  /// InputError for that path, so `reason` is then the message alone).
  void add(const std::string& path, const std::exception& error);
  std::size_t size() const;
  /// Throws a one-line error "N of TOTAL inputs were skipped (named above)" if there were any.
  void throw_if_any(std::size_t total) const;

 private:
  mutable std::mutex mutex_;  // one report at a time from the worker threads
  Report report_;
  std::size_t count_ = 0;
};

/// Reads `paths` in parallel (a progress bar on stderr with `show_progress` and several paths).
/// With `skipped`, an unreadable file goes there instead of stopping the batch; `kept` gets the
/// index in `paths` of each surface returned.
std::vector<Surface> read_surfaces(const std::vector<std::string>& paths, const ReadOptions& read,
                                   bool show_progress, SkippedInputs* skipped,
                                   std::vector<std::size_t>& kept);
/// The same where any unreadable file stops the batch: one surface per path.
std::vector<Surface> read_surfaces(const std::vector<std::string>& paths, const ReadOptions& read,
                                   bool show_progress);

/// Fingerprints `surfaces` in parallel at every scale of `scales` within `limits`: one vector of
/// scales per surface. With `skipped`, a surface that cannot be fingerprinted is recorded there
/// (by its name) and gets an empty vector. `show_progress`: a bar on stderr over the surfaces, or
/// for a single surface over its shingles when there are many (it is checked against the limits
/// before the bar is drawn).
std::vector<std::vector<Fingerprint>> fingerprint_surfaces(
    const std::vector<Surface>& surfaces, const std::vector<FingerprintParams>& scales,
    const ResourceLimits& limits, bool show_progress, SkippedInputs* skipped = nullptr);

/// One input of a batch that mixes .fp files and shapes.
struct BatchInput {
  std::string path;
  std::vector<Fingerprint> scales;  ///< empty when the input was skipped
  std::optional<Surface> surface;   ///< when the input was a shape, not a .fp file
};

/// Reads every one of `paths` as a shape and fingerprints them with parameters resolved by
/// `options` over all of them; `on_parameters` (if set) sees those parameters before the
/// fingerprinting starts. Inputs skipped (with `skipped`) keep their slot with no scales.
std::vector<BatchInput> fingerprint_shapes(
    const std::vector<std::string>& paths, const BatchOptions& options, const ReadOptions& read,
    bool show_progress, SkippedInputs* skipped = nullptr,
    const std::function<void(const BatchParameters&)>& on_parameters = {});

/// Reads .fp files as they are and fingerprints every other input so that it compares with them:
/// with the first .fp file's parameters when there is one (the parameter flags of `options`
/// then play no part; the resource limits do), else with parameters resolved by `options` over
/// all the shapes. `on_parameters` (if set) sees those parameters before the fingerprinting
/// starts. Inputs skipped (with `skipped`) keep their slot with no scales.
std::vector<BatchInput> fingerprint_inputs(
    const std::vector<std::string>& paths, const BatchOptions& options, const ReadOptions& read,
    bool show_progress, SkippedInputs* skipped = nullptr,
    const std::function<void(const BatchParameters&)>& on_parameters = {});

}  // namespace shapeprint
