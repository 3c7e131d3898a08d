// shapeprint exact A B: the exact resemblance of the two full signature multisets.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/compare_matrix.h"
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
  const std::vector<Surface> surfaces =
      read_surfaces({c.a, c.b}, c.shape.read_options(), !c.shape.quiet);
  const std::vector<FingerprintParams> scales = c.shape.resolve(surfaces);
  const ExactComparison exact =
      compare_exactly(surfaces[0], surfaces[1], scales, c.shape.batch_options().limits);
  const double r = exact.resemblance;
  const std::size_t shingles_a = exact.shingles_a, shingles_b = exact.shingles_b;
  nlohmann::json per_scale = nlohmann::json::array();
  for (std::size_t s = 0; s < scales.size(); ++s)
    per_scale.push_back({{"rho", scales[s].shingles.rho}, {"resemblance", exact.per_scale[s]}});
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
