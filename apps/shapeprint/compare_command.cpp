// shapeprint compare A B: the estimated resemblance of two fingerprints (.fp files, or shapes
// fingerprinted with the other's parameters).
#include <cstdio>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct CompareCommand {
  std::string a, b;
  bool json = false;
  ShapeOptions shape;
};

void run(const CompareCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  std::vector<BatchInput> inputs = fingerprint_inputs(
      {c.a, c.b}, c.shape.batch_options(), c.shape.read_options(), !c.shape.quiet, nullptr,
      [&](const BatchParameters& p) { c.shape.report(p); });
  const std::vector<Fingerprint>& a = inputs[0].scales;
  const std::vector<Fingerprint>& b = inputs[1].scales;
  const MultiScaleEstimate r = estimate_resemblance(a, b);
  if (c.json) {
    nlohmann::json out = {
        {"a", c.a}, {"b", c.b}, {"resemblance", r.combined}, {"matches", r.matches}, {"m", r.m}};
    if (a.size() > 1) {
      nlohmann::json scales = nlohmann::json::array();
      for (std::size_t s = 0; s < a.size(); ++s)
        scales.push_back({{"rho", a[s].params.shingles.rho},
                          {"resemblance", r.scales[s].resemblance},
                          {"matches", r.scales[s].matches},
                          {"m", r.scales[s].m}});
      out["scales"] = scales;
    }
    print_json(out);
    return;
  }
  std::printf("%.4f\t(%d of %d min-hashes agree)\n", r.combined, r.matches, r.m);
  if (a.size() > 1)
    for (std::size_t s = 0; s < a.size(); ++s)
      std::printf("  rho %-10.6g %.4f\t(%d of %d)\n", a[s].params.shingles.rho,
                  r.scales[s].resemblance, r.scales[s].matches, r.scales[s].m);
}

}  // namespace

void register_compare_command(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  CLI::App* sub = app.add_subcommand("compare", "estimate the resemblance of two fingerprints");
  sub->add_option("a", c->a,
                  "first .fp file, or a shape (fingerprinted with the parameters of the other "
                  ".fp file, else with the flags below)")
      ->required();
  sub->add_option("b", c->b, "second .fp file or shape")->required();
  sub->add_flag("--json", c->json, "print {resemblance, matches, m[, scales]} as JSON");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
