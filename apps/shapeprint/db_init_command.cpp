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
  ShapeOptions shape;
};

StoreHeader header_for(const InitCommand& c) {
  StoreHeader h;
  h.normalization = normalization_from_string(c.normalization);
  ParameterRequest r = c.shape.effective_request();
  if (c.shape.rhos.size() > 1)
    throw std::invalid_argument("a database holds single-scale fingerprints: give one --rho");
  if (c.shape.rhos.size() == 1) r.rho = c.shape.rhos[0];
  if (h.normalization == Normalization::None && (!r.delta || !r.rho))
    throw std::invalid_argument(
        "without --normalize the database keeps absolute lengths: give --delta and --rho in the "
        "shapes' units, or choose --normalize diagonal|area for models in arbitrary units");
  // Normalised shapes have unit diagonal (or unit sqrt(area)), so relative defaults apply to 1.
  h.params = resolve_parameters(r, 1.0);
  h.lsh_threshold = c.threshold;
  h.lsh = c.bands > 0 ? LshBands{c.bands, c.rows > 0 ? c.rows : h.params.m / c.bands}
                      : choose_lsh_bands(h.params.m, c.threshold);
  return h;
}

void run(const InitCommand& c) {
  const std::unique_ptr<FingerprintStore> store = create_store(c.location, header_for(c));
  const StoreHeader& h = store->header();
  if (!c.shape.quiet)
    std::fprintf(stderr,
                 "created %s: delta %.6g, rho %.6g, m %d, normalisation %s, LSH %d bands x %d rows "
                 "(threshold %.2f)\n",
                 store->location().c_str(), h.params.sampling.delta, h.params.shingles.rho,
                 h.params.m, to_string(h.normalization).c_str(), h.lsh.bands, h.lsh.rows,
                 h.lsh_threshold);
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
      ->check(CLI::Range(0.01, 0.99));
  sub->add_option("--bands", c->bands, "LSH bands (overrides --threshold)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--rows", c->rows, "LSH rows per band (default m / bands)")
      ->check(CLI::PositiveNumber);
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
