// shapeprint db init DB [parameter flags] [--normalize MODE]: a new, empty database whose
// fingerprint parameters are fixed from now on.
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct InitCommand {
  std::string location;
  std::string normalization = "none";
  double threshold = 0.3;
  int bands = 0, rows = 0;
  std::string entries = "compact";
  ShapeOptions shape;
};

void run(const InitCommand& c) {
  StoreRequest request;
  request.batch = c.shape.batch_options();
  request.normalization = normalization_from_string(c.normalization);
  request.lsh_threshold = c.threshold;
  request.lsh_bands = c.bands;
  request.lsh_rows = c.rows;
  request.entries = entry_form_from_string(c.entries);
  const std::unique_ptr<FingerprintStore> store =
      create_store(c.location, make_store_header(request));
  const StoreHeader& h = store->header();
  if (!c.shape.quiet)
    std::fprintf(stderr,
                 "created %s: delta %.6g, rho %.6g, m %d, normalisation %s, LSH %d bands x %d rows "
                 "(threshold %.2f), %s entries\n",
                 store->location().c_str(), h.params.sampling.delta, h.params.shingles.rho,
                 h.params.m, to_string(h.normalization).c_str(), h.lsh.bands, h.lsh.rows,
                 h.lsh_threshold, to_string(h.entries).c_str());
}

}  // namespace

void register_db_init_command(CLI::App& db) {
  auto c = std::make_shared<InitCommand>();
  CLI::App* sub = db.add_subcommand("init", "create an empty database with fixed parameters");
  add_db_argument(*sub, c->location);
  sub->add_option("--normalize", c->normalization,
                  "scale every shape before fingerprinting: none (absolute lengths; give --delta "
                  "and --rho), diagonal (unit principal-axes box diagonal) or area (unit area)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "diagonal", "area"}));
  sub->add_option("--threshold", c->threshold,
                  "resemblance the LSH index is tuned to find (chooses bands and rows)")
      ->capture_default_str()
      ->check(within(0.01, 0.99));
  sub->add_option("--entries", c->entries,
                  "what is kept of each shape: compact (16-bit keys and quantised shingle "
                  "locations, about 14 kB: every command) or keys-only (about 5 kB: query, list, "
                  "embed, evaluate; not duplicates)")
      ->capture_default_str()
      ->check(CLI::IsMember({"compact", "keys-only"}));
  sub->add_option("--bands", c->bands, "LSH bands (overrides --threshold)")->check(positive());
  sub->add_option("--rows", c->rows, "LSH rows per band (default m / bands)")->check(positive());
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
