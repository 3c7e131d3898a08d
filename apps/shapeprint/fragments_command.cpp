// shapeprint fragments A B: fit two fragments of a broken object together (Figure 9;
// applications/fit_fragments.h).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/fit_fragments.h"
#include "shapeprint/applications/motion_json.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/plot/point_render.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct FragmentsCommand {
  std::string a, b, out;
  bool json = false;
  FragmentOptions options;
  ShapeOptions shape;
};

void run(const FragmentsCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  if (!c.out.empty()) prepare_output_folder(c.out);
  const std::vector<Surface> surfaces =
      read_surfaces({c.a, c.b}, c.shape.read_options(), !c.shape.quiet);
  std::vector<FingerprintParams> scales = c.shape.resolve(surfaces);
  if (scales.size() != 1) throw std::invalid_argument("fragments uses one scale: give one --rho");
  FragmentOptions options = c.options;
  options.limits = c.shape.batch_options().limits;
  const FragmentFit fit = fit_fragments(surfaces[0], surfaces[1], scales[0], options);
  const PairRegistration& r = fit.registration;

  nlohmann::json files = nlohmann::json::array();
  if (!c.out.empty() && r.accepted) {
    // Both fragments in A's frame, A blue and B orange.
    Surface merged;
    std::vector<Eigen::Vector3d> colours;
    merged.vertices = fit.points_a.vertices;
    colours.assign(fit.points_a.vertices.size(), Eigen::Vector3d(0.12, 0.47, 0.71));
    for (const Eigen::Vector3d& v : transformed(fit.points_b.vertices, r.source_to_target))
      merged.vertices.push_back(v), colours.emplace_back(1.0, 0.5, 0.05);
    const std::string path = (std::filesystem::path(c.out) / "fitted.ply").string();
    write_surface(merged, path, colours);
    files.push_back(path);
    const std::string png = (std::filesystem::path(c.out) / "fitted.png").string();
    write_point_render_png(
        png, "fragments fitted together", merged.vertices, colours,
        {{surfaces[0].name, colours.front()}, {surfaces[1].name, colours.back()}});
    files.push_back(png);
  }
  if (c.json) {
    print_json({{"a", c.a},
                {"b", c.b},
                {"complement_resemblance", fit.hints.resemblance.resemblance},
                {"plain_resemblance", fit.plain_resemblance},
                {"matched_pairs", fit.hints.matches.size()},
                {"consistent_pairs", fit.consistent.size()},
                {"transform", motion_to_json(r.source_to_target)},
                {"fitness", r.fitness},
                {"rmse", r.rmse},
                {"normal_agreement", r.normal_agreement},
                {"stability", r.stability},
                {"fitted", r.accepted},
                {"roles_swapped", fit.roles_swapped},
                {"refusal", to_string(r.refusal)},
                {"swapped_refusal", to_string(fit.swapped_refusal)},
                {"files", files}});
  } else {
    std::printf(
        "complement resemblance %.4f (%zu matched shingle pairs, %zu consistent); plain %.4f\n",
        fit.hints.resemblance.resemblance, fit.hints.matches.size(), fit.consistent.size(),
        fit.plain_resemblance);
    std::printf("%s: fitness %.3f, rmse %.3g, normal agreement %.3f, stability %.4f\n",
                r.accepted ? (fit.roles_swapped ? "fitted (A's complement onto B)" : "fitted")
                           : "no fit found",
                r.fitness, r.rmse, r.normal_agreement, r.stability);
    std::printf("B into A's frame:\n");
    for (int i = 0; i < 4; ++i)
      std::printf("  %10.6f %10.6f %10.6f %10.6f\n", r.source_to_target(i, 0),
                  r.source_to_target(i, 1), r.source_to_target(i, 2), r.source_to_target(i, 3));
  }
  if (!r.accepted)
    throw std::runtime_error(std::string("the fragments do not fit: B's complement onto A was "
                                         "refused on ") +
                             to_string(r.refusal) + ", A's onto B on " +
                             to_string(fit.swapped_refusal) + " (nothing written)");
}

}  // namespace

void register_fragments_command(CLI::App& app) {
  auto c = std::make_shared<FragmentsCommand>();
  c->shape.batch = fragment_batch_defaults();
  CLI::App* sub = app.add_subcommand(
      "fragments",
      "fit two fragments together: B's complement fingerprint finds where it mates "
      "with A, then a registration fits it");
  sub->add_option("a", c->a, "first fragment (mesh or oriented cloud)")->required();
  sub->add_option("b", c->b, "second fragment")->required();
  sub->add_option("-o,--out", c->out, "folder for fitted.ply (A blue, B orange, in A's frame)");
  sub->add_flag("--json", c->json,
                "print {complement_resemblance, transform (B into A, 4x4 rows), fitness, rmse, "
                "fitted, ...}");
  sub->add_option("--voxel", c->options.registration.voxel_size,
                  "registration voxel; default 1% of the larger diagonal")
      ->check(positive());
  sub->add_option("--min-fitness", c->options.registration.min_fitness,
                  "accept: share of the smaller fragment matched")
      ->capture_default_str();
  sub->add_option("--min-stability", c->options.registration.min_stability,
                  "accept: how firmly the fracture faces hold the fit (0: faces that can slide "
                  "on each other, such as flat cuts, pass this test; the fitness, RMSE and normal "
                  "tests still apply)")
      ->capture_default_str();
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
