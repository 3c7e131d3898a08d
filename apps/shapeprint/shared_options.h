// Flags and steps shared by several subcommands: fingerprint parameters, input reading, --jobs.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/pipeline/resource_limits.h"

namespace shapeprint::cli {

/// Everything a command needs to read shapes and fingerprint them with shared parameters.
struct ShapeOptions {
  ParameterRequest request;
  std::string sampler = "repulsion";
  std::string signature_code = to_string(FingerprintParams{}.signature.code);
  std::string spin_beta = to_string(SpinBeta::Angle);
  std::vector<double> viewpoint;  // empty or x y z
  int jobs = 0;                   // 0 = all cores
  bool quiet = false;
  bool allow_large = false;  // --allow-large: no resource limits

  std::vector<double> rhos;  // --rho: one value, or several for a multi-scale fingerprint
  bool fragile = false;      // --fragile: the authentication preset
  bool scans = false;        // --scans: the range-scan preset
  /// Apply the range-scan preset when every input is a single-view cloud and no length was
  /// given; off for commands with a preset of their own (align).
  bool scan_defaults_for_scans = true;

  /// The request with the sampler, signature code and --fragile preset applied (rhos not yet).
  ParameterRequest effective_request() const;
  /// The absolute parameters for `surfaces`, one set per scale (printed on stderr unless quiet).
  std::vector<FingerprintParams> resolve(const std::vector<Surface>& surfaces) const;
  ReadOptions read_options() const;
  /// The default limits, or none with --allow-large.
  ResourceLimits limits() const;
};

/// Adds --delta, --rho, --m, --seed, --sampler, spin-image, Rabin, --viewpoint, --jobs, --quiet.
void add_shape_options(CLI::App& command, ShapeOptions& options);

/// Limits TBB to `jobs` threads for the lifetime of the returned object (0 = all cores).
std::shared_ptr<void> limit_threads(int jobs);

/// Reads all `paths` in parallel, with a progress bar when there is more than one.
std::vector<Surface> read_surfaces(const std::vector<std::string>& paths,
                                   const ShapeOptions& options);

/// Inputs a batch command left out with --keep-going: each named with its reason on stderr as
/// it is found, and the command exits non-zero at the end (throw_if_any).
class SkippedInputs {
 public:
  void add(const std::string& path, const std::string& reason);
  std::size_t size() const;
  /// Throws a one-line error "N of TOTAL inputs were skipped (named above)" if there were any.
  void throw_if_any(std::size_t total) const;

 private:
  mutable std::mutex mutex_;  // one message at a time from the worker threads
  std::size_t count_ = 0;
};

/// Like read_surfaces, but with `skipped` an unreadable file goes there instead of stopping the
/// batch. Returns the surfaces read, and in `kept` the index in `paths` of each.
std::vector<Surface> read_surfaces(const std::vector<std::string>& paths,
                                   const ShapeOptions& options, SkippedInputs* skipped,
                                   std::vector<std::size_t>& kept);

/// Fingerprints `surfaces` in parallel at every scale of `scales` within `limits`, with a
/// progress bar: one vector of scales per surface. With `skipped`, a surface that cannot be
/// fingerprinted (named by `paths`) is recorded there and gets an empty vector instead of stopping
/// the batch.
std::vector<std::vector<Fingerprint>> fingerprint_surfaces(
    const std::vector<Surface>& surfaces, const std::vector<FingerprintParams>& scales,
    const ResourceLimits& limits, bool show_progress, SkippedInputs* skipped = nullptr);

/// Prints a JSON document on stdout.
void print_json(const nlohmann::json& document);

}  // namespace shapeprint::cli
