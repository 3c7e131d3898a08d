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
  const std::vector<FingerprintParams> scales = c.shape.resolve(surfaces);
  // Per scale; several scales combine as their mean, like compare's multi-scale estimate.
  nlohmann::json per_scale = nlohmann::json::array();
  double sum = 0;
  std::size_t shingles_a = 0, shingles_b = 0;
  for (const FingerprintParams& params : scales) {
    const ShapeSignatures sa =
        compute_signatures(surfaces[0], params, nullptr, {}, c.shape.limits());
    const ShapeSignatures sb =
        compute_signatures(surfaces[1], params, nullptr, {}, c.shape.limits());
    const double r = exact_resemblance(sa.signatures, sb.signatures);
    sum += r;
    shingles_a = sa.signatures.size(), shingles_b = sb.signatures.size();
    per_scale.push_back({{"rho", params.shingles.rho}, {"resemblance", r}});
  }
  const double r = sum / static_cast<double>(scales.size());
  if (c.json) {
    nlohmann::json out = {{"a", c.a},
                          {"b", c.b},
                          {"resemblance", r},
                          {"shingles_a", shingles_a},
                          {"shingles_b", shingles_b},
                          {"parameters", to_json(scales[0])}};
    if (scales.size() > 1) out["scales"] = per_scale;
    print_json(out);
    return;
  }
  std::printf("%.4f\t(exact, %zu and %zu shingles)\n", r, shingles_a, shingles_b);
  if (scales.size() > 1)
    for (const auto& s : per_scale)
      std::printf("  rho %-10.6g %.4f\n", s["rho"].get<double>(), s["resemblance"].get<double>());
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
