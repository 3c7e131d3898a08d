// shapeprint matrix FILES...: pairwise resemblance matrix (Figure 5) as a table, CSV and heat map.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/compare_matrix.h"
#include "shapeprint/plot/heatmap.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct MatrixCommand {
  std::vector<std::string> files;
  std::string csv, png, score = "resemblance";
  bool json = false;
  bool keep_going = false;
  ShapeOptions shape;
};

/// Appends `v` as printf's "%.6g" (an ostream's default) writes it, or with `width` and
/// `precision` as "%*.*f". std::to_chars gives the same digits several times faster than printf,
/// which formatting the million numbers of a 1000-shape matrix twice had spent a third of the
/// run in.
void append_number(std::string& out, double v, int width = 0, int precision = -1) {
  char digits[64];
  const auto end =
      precision < 0
          ? std::to_chars(digits, digits + sizeof digits, v, std::chars_format::general, 6).ptr
          : std::to_chars(digits, digits + sizeof digits, v, std::chars_format::fixed, precision)
                .ptr;
  if (end - digits < width) out.append(width - (end - digits), ' ');
  out.append(digits, end);
}

void run(const MatrixCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  SkippedInputs skipped = skipped_on_stderr();
  const MatrixScore score = matrix_score_from_string(c.score);
  const bool registered = needs_shapes(score);
  std::vector<std::vector<Fingerprint>> fps;
  std::vector<Surface> shapes;
  for (BatchInput& input : fingerprint_inputs(
           c.files, c.shape.batch_options(), c.shape.read_options(), !c.shape.quiet,
           c.keep_going ? &skipped : nullptr, [&](const BatchParameters& p) { c.shape.report(p); }))
    if (!input.scales.empty()) {
      if (registered && !input.surface)
        throw std::invalid_argument(input.path + ": --score " + c.score +
                                    " needs shapes, not .fp files");
      fps.push_back(std::move(input.scales));
      if (registered) shapes.push_back(std::move(*input.surface));
    }
  if (fps.empty()) throw std::runtime_error("no input could be read");
  const std::size_t n = fps.size();
  std::vector<std::string> names;
  for (const auto& fp : fps) names.push_back(fp[0].name);
  const std::vector<std::vector<double>> r = score_matrix(fps, shapes, score);
  const char* title = score == MatrixScore::Registered ? "registered fitness"
                      : score == MatrixScore::Evidence
                          ? "overlap evidence (registered, else verified)"
                      : score == MatrixScore::Verified ? "verified overlap"
                                                       : "estimated resemblance";

  if (!c.csv.empty()) {
    write_atomically(c.csv, [&](const std::string& temporary) {
      std::ofstream out(temporary);
      for (const auto& name : names) out << "," << csv_field(name);
      out << "\n";
      std::string row;
      for (std::size_t i = 0; i < n; ++i) {
        row = csv_field(names[i]);
        for (std::size_t j = 0; j < n; ++j) row += ',', append_number(row, r[i][j]);
        out << row << "\n";
      }
      if (!out) throw InputError(c.csv, "cannot write the CSV file");
    });
  }
  if (!c.png.empty())
    write_heatmap_png(
        c.png,
        std::string(title) + " (m = " + std::to_string(fps.front()[0].params.m) +
            (fps.front().size() > 1 ? ", mean of " + std::to_string(fps.front().size()) + " scales)"
                                    : ")"),
        names, r);
  if (c.json) {
    print_json({{"names", names}, {c.score, r}});
  } else {
    std::printf("%-16s", "");
    for (const auto& name : names) std::printf(" %s", fit_columns(name, 8, true).c_str());
    std::printf("\n");
    std::string row;
    for (std::size_t i = 0; i < n; ++i) {
      row.clear();
      for (std::size_t j = 0; j < n; ++j) row += ' ', append_number(row, r[i][j], 8, 3);
      std::printf("%s%s\n", fit_columns(names[i], 16).c_str(), row.c_str());
    }
  }
  skipped.throw_if_any(c.files.size());
}

}  // namespace

void register_matrix_command(CLI::App& app) {
  auto c = std::make_shared<MatrixCommand>();
  CLI::App* sub = app.add_subcommand(
      "matrix", "pairwise resemblance matrix of fingerprints (or of shapes, fingerprinted first)");
  sub->add_option("files", c->files, ".fp files, or meshes/scans to fingerprint")
      ->required()
      ->expected(2, -1);
  sub->add_option("--csv", c->csv, "write the matrix as CSV (header row of names)");
  sub->add_option("--png", c->png, "write a heat-map picture");
  sub->add_option("--score", c->score,
                  "resemblance: the estimated resemblance; verified: the share of the m "
                  "min-hashes whose matched shingles one rigid motion explains (tracks the "
                  "overlap of partial scans better; single-scale only); registered (shapes "
                  "only, seconds a pair): each pair registered as align registers it, the "
                  "share of the first within a voxel of the second if the pose passes every "
                  "acceptance test, else 0; evidence (shapes only, as slow): the overlap "
                  "measured in the registered pose (the smaller share of either within the "
                  "ICP distance of the other) when it passes, else the verified score")
      ->check(CLI::IsMember({"resemblance", "verified", "registered", "evidence"}))
      ->capture_default_str();
  sub->add_flag("--json", c->json,
                "print {names, resemblance | verified | registered | evidence} as JSON");
  sub->add_flag("--keep-going", c->keep_going,
                "leave out each input that cannot be read or fingerprinted (named on stderr), "
                "compare the rest, and exit with status 1 at the end");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
