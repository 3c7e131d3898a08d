// shapeprint exact A B: the exact resemblance of the two full signature multisets.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct ExactCommand {
  std::string a, b;
  bool json = false;
  ShapeOptions shape;
};

void run(const ExactCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  std::vector<Surface> surfaces = read_surfaces({c.a, c.b}, c.shape);
  const FingerprintParams params = c.shape.resolve(surfaces);
  const ShapeSignatures sa = compute_signatures(surfaces[0], params);
  const ShapeSignatures sb = compute_signatures(surfaces[1], params);
  const double r = exact_resemblance(sa.signatures, sb.signatures);
  if (c.json) {
    print_json({{"a", c.a},
                {"b", c.b},
                {"resemblance", r},
                {"shingles_a", sa.signatures.size()},
                {"shingles_b", sb.signatures.size()},
                {"parameters", to_json(params)}});
  } else {
    std::printf("%.4f\t(exact, %zu and %zu shingles)\n", r, sa.signatures.size(),
                sb.signatures.size());
  }
}

}  // namespace

void register_exact_command(CLI::App& app) {
  auto c = std::make_shared<ExactCommand>();
  CLI::App* sub = app.add_subcommand(
      "exact", "exact signature-multiset resemblance of two shapes (ground truth for compare)");
  sub->add_option("a", c->a, "first mesh or scan")->required();
  sub->add_option("b", c->b, "second mesh or scan")->required();
  sub->add_flag("--json", c->json, "print the result as JSON");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
