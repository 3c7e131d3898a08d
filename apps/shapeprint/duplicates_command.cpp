// shapeprint duplicates FILES...: every copy, variant and part among the inputs, grouped.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/find_duplicates.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/plot/contact_sheet.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct DuplicatesCommand {
  std::vector<std::string> files;
  std::string csv, png, db;
  bool json = false, keep_going = false, quiet = false, no_parts = false, no_pieces = false,
       no_surface_check = false;
  int jobs = 0;
  std::vector<double> viewpoint;
  DuplicateOptions options;
};

std::string optional_text(const std::optional<double>& v, int digits) {
  return v ? significant(*v, digits) : "";
}

void write_csv(const std::string& path, const Duplicates& d) {
  write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << "a,b,relation,resemblance,verified,surface_share,containment,verified_containment,"
           "mirrored,piece\n";
    for (const DuplicatePair& p : d.pairs)
      out << csv_field(d.paths[p.a]) << ',' << csv_field(d.paths[p.b]) << ','
          << to_string(p.relation) << ',' << significant(p.resemblance, 4) << ','
          << significant(p.verified, 4) << ',' << optional_text(p.surface_share, 4) << ','
          << optional_text(p.containment, 4) << ',' << optional_text(p.verified_containment, 4)
          << ',' << (p.mirrored ? "true" : "false") << ','
          << (p.piece ? std::to_string(p.piece) : "") << '\n';
    if (!out) throw InputError(path, "cannot write the CSV file");
  });
}

/// DIR/group_NNN.png per group: each member's thumbnail, captioned with its file name and how it
/// relates to the group's first member (when they were paired).
void write_contact_sheets(const std::string& dir, const Duplicates& d, const ReadOptions& read) {
  constexpr std::size_t kMaxPoints = 20000;  // enough for a 240-pixel thumbnail
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    const std::vector<std::size_t>& members = d.groups[g];
    std::vector<Thumbnail> thumbnails;
    for (std::size_t i : members) {
      const Surface s = read_surface(d.paths[i], read);
      Thumbnail t;
      t.caption = std::filesystem::path(d.paths[i]).filename().string();
      for (const DuplicatePair& p : d.pairs)
        if (i != members[0] && ((p.a == members[0] && p.b == i) || (p.b == members[0] && p.a == i)))
          t.caption += " (" + to_string(p.relation) + (p.mirrored ? ", mirrored" : "") + ")";
      t.points = vertex_sample(s, kMaxPoints);
      thumbnails.push_back(std::move(t));
    }
    char name[32];
    std::snprintf(name, sizeof name, "group_%03zu.png", g + 1);
    write_contact_sheet_png(
        (std::filesystem::path(dir) / name).string(),
        "group " + std::to_string(g + 1) + ": " + std::to_string(members.size()) + " related files",
        thumbnails);
  }
}

void print_table(const Duplicates& d) {
  std::printf("%zu files, %zu candidate pairs compared, %zu related pairs in %zu groups\n",
              d.paths.size(), d.candidate_pairs, d.pairs.size(), d.groups.size());
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    std::printf("group %zu:", g + 1);
    for (std::size_t i : d.groups[g]) std::printf(" %s", d.paths[i].c_str());
    std::printf("\n");
  }
  if (d.pairs.empty()) return;
  // Paths last and whole: a table cut to columns would hide which file is which.
  std::printf(
      "relation resemblance verified surface containment mirrored  a -> b (a part first; the "
      "piece of b it matches)\n");
  for (const DuplicatePair& p : d.pairs) {
    const std::string containment = optional_text(p.verified_containment, 3);
    const std::string surface = optional_text(p.surface_share, 3);
    const std::string piece = p.piece ? " (piece " + std::to_string(p.piece) + ")" : "";
    std::printf("%-8s %11.3f %8.3f %7s %11s %-8s  %s -> %s%s\n", to_string(p.relation).c_str(),
                p.resemblance, p.verified, surface.empty() ? "-" : surface.c_str(),
                containment.empty() ? "-" : containment.c_str(), p.mirrored ? "yes" : "no",
                d.paths[p.a].c_str(), d.paths[p.b].c_str(), piece.c_str());
  }
}

void run(DuplicatesCommand& c) {
  auto threads = limit_threads(c.jobs);
  SkippedInputs skipped = skipped_on_stderr();
  c.options.parts = !c.no_parts;
  c.options.surface_check = !c.no_surface_check;
  c.options.pieces = !c.no_pieces;
  c.options.read = read_options_for(c.viewpoint);
  c.options.show_progress = !c.quiet;
  if (c.db.empty() == c.files.empty())
    throw std::invalid_argument("duplicates takes FILES (two or more) or --db STORE, not both");
  if (c.db.empty() && c.files.size() < 2)
    throw std::invalid_argument("duplicates needs at least two files");
  if (!c.png.empty() && !c.db.empty())
    throw std::invalid_argument("--png draws the files; a store holds fingerprints only");
  if (!c.png.empty()) prepare_output_folder(c.png);
  Duplicates d;
  if (c.db.empty()) {
    d = find_duplicates(c.files, c.options, c.keep_going ? &skipped : nullptr);
  } else {
    const std::unique_ptr<FingerprintStore> store = open_store(c.db);
    d = find_duplicates(*store, c.options);
    if (!c.quiet)
      std::fprintf(stderr, "%s\n",
                   d.joined_by_store
                       ? "duplicates: the database joined its LSH index"
                       : ("duplicates: joined in memory (the store's LSH index is banded for "
                          "resemblance " +
                          significant(store->header().lsh_threshold, 3) + ", above --min " +
                          significant(c.options.min_resemblance, 3) + ")")
                             .c_str());
  }
  if (d.paths.empty() && c.db.empty()) throw std::runtime_error("no input could be read");
  if (!c.csv.empty()) write_csv(c.csv, d);
  if (!c.png.empty()) write_contact_sheets(c.png, d, c.options.read);
  if (c.json)
    print_json(to_json(d));
  else
    print_table(d);
  skipped.throw_if_any(c.files.size());
}

}  // namespace

void register_duplicates_command(CLI::App& app) {
  auto c = std::make_shared<DuplicatesCommand>();
  CLI::App* sub = app.add_subcommand(
      "duplicates",
      "find every copy, variant and part among meshes or scans: scale-normalised fingerprints "
      "and absolute part scales, candidate pairs from an LSH self-join, re-ranked and grouped");
  sub->add_option("files", c->files, "meshes or scans (any supported format)")->expected(0, -1);
  sub->add_option("--db", c->db,
                  "join the fingerprints of this store instead (copies and variants: a store "
                  "holds one scale, so no parts)");
  sub->add_option("--min", c->options.min_resemblance,
                  "scale-normalised resemblance from which a pair is a variant")
      ->capture_default_str()
      ->check(within(1e-3, 1));
  sub->add_option("--copy", c->options.copy_resemblance,
                  "resemblance from which a pair is a copy (moved, re-saved, rescaled, mirrored)")
      ->capture_default_str()
      ->check(within(1e-3, 1));
  sub->add_option("--containment", c->options.min_containment,
                  "share of the smaller shape's part-scale shingles found in the larger from "
                  "which it is a part")
      ->capture_default_str()
      ->check(within(1e-3, 1));
  sub->add_option("--part-size", c->options.part_size_ratio,
                  "a pair reaching --containment is a part, even when it resembles as a variant, "
                  "if the smaller holds at most this share of the larger's part-scale shingles "
                  "(0: never)")
      ->capture_default_str()
      ->check(within(0, 1));
  sub->add_option("--surface-share", c->options.min_surface_share,
                  "a pair whose fingerprints resemble but do not verify is a variant when this "
                  "share of either surface lies on the other in the pair's motion")
      ->capture_default_str()
      ->check(within(1e-3, 1));
  sub->add_flag("--no-surface-check", c->no_surface_check,
                "relate pairs by their fingerprints alone (never compare the surfaces)");
  sub->add_flag("--no-parts", c->no_parts,
                "skip the part scales (one fingerprint a shape instead of three; no containment)");
  sub->add_flag("--no-pieces", c->no_pieces,
                "do not fingerprint the separate pieces of a mesh apart (a plate of copies, a "
                "model saved beside another)");
  sub->add_option("--csv", c->csv, "write the related pairs as CSV");
  sub->add_option("--png", c->png,
                  "write a contact sheet per group into this folder (group_001.png, ...)");
  sub->add_flag("--json", c->json,
                "print {files, candidate_pairs, groups: [{members}], pairs: [{a, b, resemblance, "
                "verified, surface_share, containment, verified_containment, size_ratio, "
                "relation, piece, "
                "mirrored, transform}]}");
  sub->add_flag("--keep-going", c->keep_going,
                "leave out each input that cannot be read or fingerprinted (named on stderr), "
                "relate the rest, and exit with status 1 at the end");
  sub->add_option("--m", c->options.m, "fingerprint length")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--seed", c->options.seed, "random seed for sampling and permutations")
      ->capture_default_str();
  add_viewpoint_option(*sub, c->viewpoint);
  add_jobs_option(*sub, c->jobs);
  sub->add_flag("-q,--quiet", c->quiet, "no progress bars");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
