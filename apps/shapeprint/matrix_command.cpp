// shapeprint matrix FILES...: pairwise resemblance matrix (Figure 5) as a table, CSV and heat map.
#include <tbb/parallel_for.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/plot/heatmap.h"
#include "shapeprint/retrieval/packed_fingerprints.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"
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

/// Reads .fp files as they are; fingerprints every other file with parameters shared by all.
/// With --keep-going, what cannot be read goes into `skipped` and is left out.
std::vector<std::vector<Fingerprint>> load_fingerprints(const MatrixCommand& c,
                                                        SkippedInputs& skipped) {
  std::vector<std::vector<Fingerprint>> out(c.files.size());
  std::vector<std::string> shape_paths;
  std::vector<std::size_t> shape_slots;
  for (std::size_t i = 0; i < c.files.size(); ++i) {
    if (is_fingerprint_file(c.files[i])) {
      try {
        out[i] = read_fingerprint_scales(c.files[i]);
      } catch (const InputError& e) {
        if (!c.keep_going) throw;
        skipped.add(c.files[i], e.what());
      }
    } else {
      shape_paths.push_back(c.files[i]);
      shape_slots.push_back(i);
    }
  }
  if (!shape_paths.empty()) {
    std::vector<std::size_t> kept;
    const std::vector<Surface> surfaces =
        read_surfaces(shape_paths, c.shape, c.keep_going ? &skipped : nullptr, kept);
    if (!surfaces.empty()) {
      auto made = fingerprint_surfaces(surfaces, c.shape.resolve(surfaces), c.shape.limits(),
                                       !c.shape.quiet, c.keep_going ? &skipped : nullptr);
      for (std::size_t k = 0; k < made.size(); ++k) out[shape_slots[kept[k]]] = std::move(made[k]);
    }
  }
  std::erase_if(out, [](const std::vector<Fingerprint>& scales) { return scales.empty(); });
  return out;
}

/// verify_overlap of every pair (each once; 1 on the diagonal).
std::vector<std::vector<double>> verified_matrix(const std::vector<std::vector<Fingerprint>>& fps) {
  const std::size_t n = fps.size();
  std::vector<std::vector<double>> v(n, std::vector<double>(n, 1.0));
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    for (std::size_t j = i + 1; j < n; ++j) v[i][j] = verify_overlap(fps[i][0], fps[j][0]).verified;
  });
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) v[i][j] = v[j][i];
  return v;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char ch : s) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

void run(const MatrixCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  SkippedInputs skipped;
  const std::vector<std::vector<Fingerprint>> fps = load_fingerprints(c, skipped);
  if (fps.empty()) throw std::runtime_error("no input could be read");
  const std::size_t n = fps.size();
  std::vector<std::string> names;
  for (const auto& fp : fps) names.push_back(fp[0].name);
  // Comparable with the first means comparable with each other; estimate_resemblance throws
  // IncompatibleError naming the pair and the differing parameters.
  for (std::size_t i = 1; i < n; ++i) estimate_resemblance(fps[0], fps[i]);
  // All scales' keys side by side: matches over all of them / (scales x m) is the combined
  // multi-scale estimate.
  PackedFingerprints packed(n == 0 ? 0 : static_cast<int>(fps[0].size()) * fps[0][0].params.m);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint64_t> keys;
    for (const Fingerprint& scale : fps[i]) {
      const std::vector<std::uint64_t> k = min_hash_keys(scale);
      keys.insert(keys.end(), k.begin(), k.end());
    }
    packed.add(static_cast<std::int64_t>(i), keys);
  }
  const bool verified = c.score == "verified";
  if (verified && fps.front().size() != 1)
    throw std::invalid_argument("--score verified needs single-scale fingerprints: one --rho");
  const std::vector<std::vector<double>> r =
      verified ? verified_matrix(fps) : resemblance_matrix(packed);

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
        std::string(verified ? "verified overlap" : "estimated resemblance") +
            " (m = " + std::to_string(fps.front()[0].params.m) +
            (fps.front().size() > 1 ? ", mean of " + std::to_string(fps.front().size()) + " scales)"
                                    : ")"),
        names, r);
  if (c.json) {
    print_json({{"names", names}, {c.score, r}});
  } else {
    std::printf("%-16s", "");
    for (const auto& name : names) std::printf(" %8.8s", name.c_str());
    std::printf("\n");
    std::string row;
    for (std::size_t i = 0; i < n; ++i) {
      row.clear();
      for (std::size_t j = 0; j < n; ++j) row += ' ', append_number(row, r[i][j], 8, 3);
      std::printf("%-16.16s%s\n", names[i].c_str(), row.c_str());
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
                  "overlap of partial scans better; single-scale only)")
      ->check(CLI::IsMember({"resemblance", "verified"}))
      ->capture_default_str();
  sub->add_flag("--json", c->json, "print {names, resemblance | verified} as JSON");
  sub->add_flag("--keep-going", c->keep_going,
                "leave out each input that cannot be read or fingerprinted (named on stderr), "
                "compare the rest, and exit with status 1 at the end");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
