// shapeprint overlap A B: where two shapes probably overlap (Figure 8), from the min-hash
// components their fingerprints agree on — without aligning them.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/write_surface.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct OverlapCommand {
  std::string a, b, out;
  bool json = false, register_shapes = false;
  ShapeOptions shape;
};

const Eigen::Vector3d kConsistent(0.95, 0.45, 0.05), kOtherMatch(0.98, 0.88, 0.55),
    kOther(0.65, 0.65, 0.65), kCentre(0.85, 0.1, 0.1);

/// Writes NAME_centres.ply (the consistent matched centres, red) and, when the shape is known,
/// NAME_overlap.ply: the shape with its consistent region orange, the rest of its matched region
/// pale, the other vertices grey.
void write_side(const std::string& dir, const std::string& name, const Surface* surface,
                const std::optional<OverlapRegion>& region,
                const std::vector<Eigen::Vector3d>& consistent_centres,
                std::vector<std::string>& written) {
  Surface points;
  points.name = name + " centres";
  points.vertices = consistent_centres;
  const std::string centres_path = (std::filesystem::path(dir) / (name + "_centres.ply")).string();
  write_surface(points, centres_path,
                std::vector<Eigen::Vector3d>(consistent_centres.size(), kCentre));
  written.push_back(centres_path);
  if (!surface || !region) return;
  std::vector<Eigen::Vector3d> colours;
  for (std::size_t i = 0; i < region->consistent.size(); ++i)
    colours.push_back(region->consistent[i] ? kConsistent
                      : region->matched[i]  ? kOtherMatch
                                            : kOther);
  const std::string path = (std::filesystem::path(dir) / (name + "_overlap.ply")).string();
  write_surface(*surface, path, colours);
  written.push_back(path);
}

void run(const OverlapCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  if (!c.out.empty()) prepare_output_folder(c.out);
  // .fp files are taken as they are; shapes are fingerprinted with parameters shared by both.
  std::vector<BatchInput> inputs = fingerprint_inputs(
      {c.a, c.b}, c.shape.batch_options(), c.shape.read_options(), !c.shape.quiet, nullptr,
      [&](const BatchParameters& p) { c.shape.report(p); });
  for (const BatchInput& input : inputs)
    if (input.scales.size() != 1) {
      if (input.surface)
        throw std::invalid_argument("overlap hints need a single-scale fingerprint: one --rho");
      require_single_scale(input.scales, input.path);
    }
  const Fingerprint& fa = inputs[0].scales.at(0);
  const Fingerprint& fb = inputs[1].scales.at(0);
  const Surface* sa = inputs[0].surface ? &*inputs[0].surface : nullptr;
  const Surface* sb = inputs[1].surface ? &*inputs[1].surface : nullptr;
  OverlapCheckOptions options;
  options.regions = !c.out.empty();
  options.register_shapes = c.register_shapes;
  if (c.register_shapes && !(sa && sb))
    throw std::invalid_argument("--register needs both shapes, not .fp files");
  const OverlapCheck check = check_overlap(fa, fb, sa, sb, options);
  const OverlapHints& hints = check.hints;
  const VerifiedOverlap& verified = check.verified;
  std::vector<std::string> written;
  if (!c.out.empty()) {
    write_side(c.out, fa.name, sa, check.region_a, matched_centres(check.consistent, true),
               written);
    write_side(c.out, fb.name, sb, check.region_b, matched_centres(check.consistent, false),
               written);
  }
  if (c.json) {
    nlohmann::json out = to_json(check, c.a, c.b);
    out["files"] = written;
    print_json(out);
    return;
  }
  std::printf(
      "%.4f\t(%d of %d min-hashes agree; %zu matched shingle pairs, %zu of them consistent)\n",
      hints.resemblance.resemblance, hints.resemblance.matches, hints.resemblance.m,
      hints.matches.size(), check.consistent.size());
  std::printf(
      "verified %.4f\t(of either side's shingle centres, the share the best of %zu motions that "
      "%zu equal signatures propose lays on the other's surface)\n",
      check.surface.overlap, check.surface.motions, check.surface.matches);
  std::printf(
      "consensus %.4f\t(%d min-hashes from %zu matched pairs that one rigid motion explains)\n",
      verified.verified, verified.inlier_components, verified.inliers);
  if (check.checked)
    std::printf("checked %.4f\t(after ICP from that motion: fitness %.3f, %s)\n",
                checked_fitness(check), check.checked->fitness,
                check.checked->accepted ? "accepted" : "rejected by align's test");
  if (check.registered)
    std::printf("registered %.4f\t(registered as align registers a pair: fitness %.3f, %s%s)\n",
                registered_fitness(check), check.registered->fitness,
                check.registered->accepted ? "accepted" : "refused: ",
                to_string(check.registered->refusal));
  if (check.registered)
    std::printf("evidence %.4f\t(%s)\n", overlap_evidence(check),
                check.registered->accepted
                    ? "the overlap measured in the registered pose"
                    : "no pose accepted: the consensus, the fingerprints' estimate");
  if (check.region_a)
    std::printf("%s: %.1f %% of the vertices in the likely overlap\n", fa.name.c_str(),
                100 * check.region_a->share);
  if (check.region_b)
    std::printf("%s: %.1f %% of the vertices in the likely overlap\n", fb.name.c_str(),
                100 * check.region_b->share);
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
                "(the smaller share of either side's shingle centres that the best motion the "
                "matches propose lays on the other's surface) and verified_transform (that "
                "motion, 4 x 4 rows, moving a onto b), consensus (share of the m min-hashes whose "
                "matched shingles one rigid motion explains), consensus_pairs, transform (that "
                "motion), checked and "
                "checked_transform (when both are shapes: the fitness after ICP from transform "
                "if it passes align's acceptance test, else 0, and that ICP's pose), files, "
                "region_fraction_a/b (share in the consistent region); with --register also "
                "registered, registered_transform, registered_refusal, registered_overlap (the "
                "smaller share of either within the ICP distance of the other in an accepted "
                "pose, else 0) and evidence (registered_overlap when accepted, else consensus)}");
  sub->add_flag("--register", c->register_shapes,
                "when both are shapes, also register them as align registers a pair (consensus "
                "motion, else RANSAC on the hinted regions; every acceptance test, ambiguity "
                "included): 'registered' is the fitness of an accepted pose, else 0 (seconds)");
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
