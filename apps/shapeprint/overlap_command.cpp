// shapeprint overlap A B: where two shapes probably overlap (Figure 8), from the min-hash
// components their fingerprints agree on — without aligning them.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/util/error.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct OverlapCommand {
  std::string a, b, out;
  bool json = false;
  ShapeOptions shape;
};

const Eigen::Vector3d kConsistent(0.95, 0.45, 0.05), kOtherMatch(0.98, 0.88, 0.55),
    kOther(0.65, 0.65, 0.65), kCentre(0.85, 0.1, 0.1);

/// One side's matched shingle centres: all, and the geometrically consistent subset.
struct Side {
  std::vector<Eigen::Vector3d> all, consistent;
};

/// Writes NAME_centres.ply (the consistent matched centres, red) and, when the shape is known,
/// NAME_overlap.ply: the shape with the union of the consistent matched shingles (balls of rho
/// around their centres) orange, that of the other matched shingles pale, the rest grey. Returns
/// the share of the shape's vertices in the orange region (-1 without the shape).
double write_side(const std::string& dir, const std::string& name, const Surface* surface,
                  const Side& side, double rho, std::vector<std::string>& written) {
  Surface points;
  points.name = name + " centres";
  points.vertices = side.consistent;
  const std::string centres_path = (std::filesystem::path(dir) / (name + "_centres.ply")).string();
  write_surface(points, centres_path,
                std::vector<Eigen::Vector3d>(side.consistent.size(), kCentre));
  written.push_back(centres_path);
  if (!surface) return -1;
  const std::vector<bool> core = points_near(surface->vertices, side.consistent, rho);
  const std::vector<bool> any = points_near(surface->vertices, side.all, rho);
  std::vector<Eigen::Vector3d> colours;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < core.size(); ++i) {
    colours.push_back(core[i] ? kConsistent : any[i] ? kOtherMatch : kOther);
    inside += core[i];
  }
  const std::string path = (std::filesystem::path(dir) / (name + "_overlap.ply")).string();
  write_surface(*surface, path, colours);
  written.push_back(path);
  return static_cast<double>(inside) / std::max<std::size_t>(1, core.size());
}

/// A 4 x 4 matrix as JSON rows.
nlohmann::json transform_rows(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3)});
  return rows;
}

void run(const OverlapCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  // .fp files are taken as they are; shapes are fingerprinted with parameters shared by both.
  std::vector<Fingerprint> fps(2);
  std::vector<std::optional<Surface>> surfaces(2);
  std::vector<std::string> paths = {c.a, c.b}, shape_paths;
  for (int i = 0; i < 2; ++i)
    if (is_fingerprint_file(paths[i]))
      fps[i] = read_fingerprint(paths[i]);
    else
      shape_paths.push_back(paths[i]);
  if (!shape_paths.empty()) {
    std::vector<Surface> read = read_surfaces(shape_paths, c.shape);
    const auto made = fingerprint_surfaces(read, c.shape.resolve(read), c.shape.limits(), false);
    for (int i = 0, k = 0; i < 2; ++i)
      if (!is_fingerprint_file(paths[i])) {
        if (made[k].size() != 1)
          throw std::invalid_argument("overlap hints need a single-scale fingerprint: one --rho");
        fps[i] = made[k][0];
        surfaces[i] = std::move(read[k]);
        ++k;
      }
  }
  const OverlapHints hints = overlap_hints(fps[0], fps[1]);
  VerifyOptions verify_options;
  verify_options.tolerance = 2 * fps[0].params.sampling.delta;
  const VerifiedOverlap verified = verify_matches(hints, verify_options);
  // With both clouds at hand: ICP from the verified motion and `align`'s acceptance test.
  std::optional<PairRegistration> checked;
  if (surfaces[0] && surfaces[1] && verified.inliers >= kMinMotionInliers) {
    RegistrationOptions registration;
    registration.voxel_size = default_voxel_size(std::vector<Surface>{*surfaces[0], *surfaces[1]});
    checked =
        check_guess(as_oriented_cloud(*surfaces[0]), as_oriented_cloud(*surfaces[1]), registration,
                    verified.a_to_b, own_view(*surfaces[0]), own_view(*surfaces[1]));
  }
  const double rho = fps[0].params.shingles.rho;
  const std::vector<MatchedShingle> consistent = consistent_matches(hints.matches, rho / 2);
  Side side_a, side_b;
  auto pair_list = [](const std::vector<MatchedShingle>& matches) {
    nlohmann::json list = nlohmann::json::array();
    for (const MatchedShingle& m : matches)
      list.push_back({{"a", {m.centre_a.x(), m.centre_a.y(), m.centre_a.z()}},
                      {"b", {m.centre_b.x(), m.centre_b.y(), m.centre_b.z()}}});
    return list;
  };
  for (const MatchedShingle& m : hints.matches)
    side_a.all.push_back(m.centre_a.cast<double>()),
        side_b.all.push_back(m.centre_b.cast<double>());
  for (const MatchedShingle& m : consistent)
    side_a.consistent.push_back(m.centre_a.cast<double>()),
        side_b.consistent.push_back(m.centre_b.cast<double>());
  std::vector<std::string> written;
  double share_a = -1, share_b = -1;
  if (!c.out.empty()) {
    std::filesystem::create_directories(c.out);
    share_a =
        write_side(c.out, fps[0].name, surfaces[0] ? &*surfaces[0] : nullptr, side_a, rho, written);
    share_b =
        write_side(c.out, fps[1].name, surfaces[1] ? &*surfaces[1] : nullptr, side_b, rho, written);
  }
  if (c.json) {
    nlohmann::json out = {{"a", c.a},
                          {"b", c.b},
                          {"resemblance", hints.resemblance.resemblance},
                          {"matches", hints.resemblance.matches},
                          {"m", hints.resemblance.m},
                          {"pairs", pair_list(hints.matches)},
                          {"consistent_pairs", pair_list(consistent)},
                          {"verified", verified.verified},
                          {"verified_pairs", verified.inliers},
                          {"transform", transform_rows(verified.a_to_b)},
                          {"files", written}};
    if (checked) {
      out["checked"] = checked->accepted ? checked->fitness : 0.0;
      out["checked_transform"] = transform_rows(checked->source_to_target);
    }
    if (share_a >= 0) out["region_fraction_a"] = share_a;
    if (share_b >= 0) out["region_fraction_b"] = share_b;
    print_json(out);
    return;
  }
  std::printf(
      "%.4f\t(%d of %d min-hashes agree; %zu matched shingle pairs, %zu of them consistent)\n",
      hints.resemblance.resemblance, hints.resemblance.matches, hints.resemblance.m,
      hints.matches.size(), consistent.size());
  std::printf(
      "verified %.4f\t(%d min-hashes from %zu matched pairs that one rigid motion explains)\n",
      verified.verified, verified.inlier_components, verified.inliers);
  if (checked)
    std::printf("checked %.4f\t(after ICP from that motion: fitness %.3f, %s)\n",
                checked->accepted ? checked->fitness : 0.0, checked->fitness,
                checked->accepted ? "accepted" : "rejected by align's test");
  if (share_a >= 0)
    std::printf("%s: %.1f %% of the vertices in the likely overlap\n", fps[0].name.c_str(),
                100 * share_a);
  if (share_b >= 0)
    std::printf("%s: %.1f %% of the vertices in the likely overlap\n", fps[1].name.c_str(),
                100 * share_b);
  for (const std::string& f : written) std::printf("wrote %s\n", f.c_str());
}

}  // namespace

void register_overlap_command(CLI::App& app) {
  auto c = std::make_shared<OverlapCommand>();
  CLI::App* sub = app.add_subcommand(
      "overlap", "where two shapes probably overlap: the shingles whose min-hashes agree");
  sub->add_option("a", c->a, "mesh, scan or .fp file")->required();
  sub->add_option("b", c->b, "mesh, scan or .fp file")->required();
  sub->add_option("-o,--out", c->out,
                  "folder for NAME_overlap.ply (the shape; orange: within rho of a consistent "
                  "matched shingle centre, pale: of another matched one) and NAME_centres.ply "
                  "(the consistent matched centres)");
  sub->add_flag("--json", c->json,
                "print {resemblance, matches, m, pairs: [{a: [x,y,z], b: [x,y,z]}], "
                "consistent_pairs (those keeping their mutual distances within rho/2), verified "
                "(share of the m min-hashes whose matched shingles one rigid motion explains), "
                "verified_pairs, transform (4 x 4 rows, moving a onto b), checked and "
                "checked_transform (when both are shapes: the fitness after ICP from transform "
                "if it passes align's acceptance test, else 0, and that ICP's pose), files, "
                "region_fraction_a/b (share in the consistent region)}");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
