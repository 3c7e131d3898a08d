// Flags and steps shared by several subcommands: fingerprint parameters, input reading, --jobs.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "shapeprint/applications/fingerprint_batch.h"

namespace shapeprint::cli {

/// Everything a command needs to read shapes and fingerprint them with shared parameters: the
/// flags, turned into the library's BatchOptions.
struct ShapeOptions {
  BatchOptions batch;   ///< request, rhos, presets; limits are set by --allow-large
  std::string sampler;  ///< empty: the preset's
  std::string signature_code = to_string(FingerprintParams{}.signature.code);
  std::string spin_beta = to_string(SpinBeta::Angle);
  std::vector<double> viewpoint;  // empty or x y z
  int jobs = 0;                   // 0 = all cores
  bool quiet = false;
  bool allow_large = false;  // --allow-large: no resource limits

  /// The batch options with the sampler, signature code, spin beta and limits applied.
  BatchOptions batch_options() const;
  ReadOptions read_options() const;
  /// Prints what resolve_batch chose on stderr (unless quiet): the scan preset when chosen, a
  /// warning for sizes that differ 10x, the parameters.
  void report(const BatchParameters& parameters) const;
  /// resolve_batch over `surfaces`, reported.
  std::vector<FingerprintParams> resolve(const std::vector<Surface>& surfaces) const;
};

/// Option checks with one-line messages: a value that is not a number says what it took (a
/// file name swallowed by a multi-value option), an out-of-range one says the bound.
CLI::Validator positive();      ///< a finite number > 0
CLI::Validator non_negative();  ///< a finite number >= 0
/// A finite number within [low, high].
CLI::Validator within(double low, double high);

/// Adds --delta, --rho, --m, --seed, --sampler, spin-image, Rabin, --viewpoint, --jobs, --quiet.
void add_shape_options(CLI::App& command, ShapeOptions& options);

/// -j,--jobs: worker threads.
void add_jobs_option(CLI::App& command, int& jobs);
/// --viewpoint x y z: the scanner position point-cloud normals are oriented towards.
void add_viewpoint_option(CLI::App& command, std::vector<double>& viewpoint);
/// The read options of a --viewpoint value (empty: none).
ReadOptions read_options_for(const std::vector<double>& viewpoint);

/// Limits TBB to `jobs` threads for the lifetime of the returned object (0 = all cores).
std::shared_ptr<void> limit_threads(int jobs);

/// A record of skipped inputs that names each on stderr as "skipped FILE: reason".
SkippedInputs skipped_on_stderr();

/// Creates the output folder `dir` and checks that files can be written in it, before any work:
/// throws InputError naming it otherwise.
void prepare_output_folder(const std::string& dir);

/// `text` as one CSV field: quoted (with quotes doubled) when it holds a comma, quote or newline.
std::string csv_field(const std::string& text);

/// Prints a JSON document on stdout.
void print_json(const nlohmann::json& document);

}  // namespace shapeprint::cli
