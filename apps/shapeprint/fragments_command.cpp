// shapeprint fragments A B: fit two fragments of a broken object together (Figure 9). B is
// fingerprinted with flipped normals (its complement), so its fracture face resembles A's; the
// agreeing shingles seed a registration of B, normals flipped, onto A.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/plot/point_render.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct FragmentsCommand {
  std::string a, b, out;
  bool json = false;
  double voxel = 0.0;
  RegistrationOptions registration;
  ShapeOptions shape;
};

void run(const FragmentsCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  const std::vector<Surface> surfaces = read_surfaces({c.a, c.b}, c.shape);
  std::vector<FingerprintParams> scales = c.shape.resolve(surfaces);
  if (scales.size() != 1) throw std::invalid_argument("fragments uses one scale: give one --rho");
  FingerprintParams complement = scales[0];
  complement.shingles.flip_normals = true;
  const ResourceLimits limits = c.shape.limits();
  const Fingerprint fa = fingerprint_surface(surfaces[0], scales[0], nullptr, {}, limits);
  const Fingerprint fb = fingerprint_surface(surfaces[1], complement, nullptr, {}, limits);
  const OverlapHints hints = overlap_hints(fa, fb);
  // For comparison: B's ordinary fingerprint, whose fracture face faces the other way.
  const double plain =
      estimate_resemblance(fa, fingerprint_surface(surfaces[1], scales[0], nullptr, {}, limits))
          .resemblance;
  const double rho = scales[0].shingles.rho;
  const std::vector<MatchedShingle> consistent = consistent_matches(hints.matches, rho / 2);
  std::vector<Eigen::Vector3d> centres_a, centres_b;
  for (const MatchedShingle& m : consistent)
    centres_a.push_back(m.centre_a.cast<double>()), centres_b.push_back(m.centre_b.cast<double>());

  // Register B's complement: its outward normals flipped, so that its fracture face meets A's
  // with normals agreeing.
  const Surface points_a = as_oriented_cloud(surfaces[0]);
  Surface points_b = as_oriented_cloud(surfaces[1]);
  for (Eigen::Vector3d& n : points_b.normals) n = -n;
  RegistrationOptions options = c.registration;
  options.voxel_size = c.voxel > 0 ? c.voxel : default_voxel_size(surfaces);
  const PairRegistration r =
      register_pair(points_b, points_a, points_near(points_b.vertices, centres_b, rho),
                    points_near(points_a.vertices, centres_a, rho), options);

  nlohmann::json files = nlohmann::json::array();
  if (!c.out.empty()) {
    std::filesystem::create_directories(c.out);
    // Both fragments in A's frame, A blue and B orange.
    Surface merged;
    std::vector<Eigen::Vector3d> colours;
    merged.vertices = points_a.vertices;
    colours.assign(points_a.vertices.size(), Eigen::Vector3d(0.12, 0.47, 0.71));
    for (const Eigen::Vector3d& v : transformed(points_b.vertices, r.source_to_target))
      merged.vertices.push_back(v), colours.emplace_back(1.0, 0.5, 0.05);
    const std::string path = (std::filesystem::path(c.out) / "fitted.ply").string();
    write_surface(merged, path, colours);
    files.push_back(path);
    const std::string png = (std::filesystem::path(c.out) / "fitted.png").string();
    write_point_render_png(png, "fragments fitted together", merged.vertices, colours,
                           {{fa.name, colours.front()}, {fb.name, colours.back()}});
    files.push_back(png);
  }
  nlohmann::json transform = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    transform.push_back({r.source_to_target(i, 0), r.source_to_target(i, 1),
                         r.source_to_target(i, 2), r.source_to_target(i, 3)});
  if (c.json) {
    print_json({{"a", c.a},
                {"b", c.b},
                {"complement_resemblance", hints.resemblance.resemblance},
                {"plain_resemblance", plain},
                {"matched_pairs", hints.matches.size()},
                {"consistent_pairs", consistent.size()},
                {"transform", transform},
                {"fitness", r.fitness},
                {"rmse", r.rmse},
                {"normal_agreement", r.normal_agreement},
                {"stability", r.stability},
                {"fitted", r.accepted},
                {"files", files}});
  } else {
    std::printf(
        "complement resemblance %.4f (%zu matched shingle pairs, %zu consistent); plain %.4f\n",
        hints.resemblance.resemblance, hints.matches.size(), consistent.size(), plain);
    std::printf("%s: fitness %.3f, rmse %.3g, normal agreement %.3f, stability %.4f\n",
                r.accepted ? "fitted" : "no fit found", r.fitness, r.rmse, r.normal_agreement,
                r.stability);
    std::printf("B into A's frame:\n");
    for (int i = 0; i < 4; ++i)
      std::printf("  %10.6f %10.6f %10.6f %10.6f\n", r.source_to_target(i, 0),
                  r.source_to_target(i, 1), r.source_to_target(i, 2), r.source_to_target(i, 3));
  }
  if (!r.accepted) throw std::runtime_error("the fragments do not fit (no verified registration)");
}

}  // namespace

void register_fragments_command(CLI::App& app) {
  auto c = std::make_shared<FragmentsCommand>();
  make_fragments_preset(c->shape.request);
  // Only the fracture faces meet, so less of the smaller fragment finds a partner.
  c->registration.min_fitness = 0.1;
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
  sub->add_option("--voxel", c->voxel, "registration voxel; default 1% of the larger diagonal")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-fitness", c->registration.min_fitness,
                  "accept: share of the smaller fragment matched")
      ->capture_default_str();
  sub->add_option("--min-stability", c->registration.min_stability,
                  "accept: how firmly the fracture faces hold the fit (0: faces that can slide "
                  "on each other, such as flat cuts, are accepted too)")
      ->capture_default_str();
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
