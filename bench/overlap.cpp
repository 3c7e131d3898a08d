// Does a score track partial-scan overlap? Virtual range scans (test/support/virtual_scanner)
// of shared meshes and the real bunny scans, fingerprinted at scan parameters; for every pair
// the true overlap from the ground-truth poses, the plain resemblance and the verified overlap
// (verify_overlap), and the clouds' own fit at the verified motion. Prints per object the ROC AUC
// of each score (pairs overlapping >= 0.3 against < 0.05), the verified motion's error on the
// overlapping pairs and the time per pair.
//
//   build/bench/overlap [--meshes FILE...] [--delta F] [--rho F] [--m M] [--tolerance F]
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "report_errors.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/plot/palette.h"
#include "shapeprint/plot/point_render.h"
#include "shapeprint/signatures/signature_code.h"
#include "shapeprint/signatures/spin_image.h"
#include "shapeprint/util/statistics.h"
#include "test_support.h"
#include "virtual_scanner.h"

using namespace shapeprint;
namespace fs = std::filesystem;

namespace {

struct PosedCloud {
  std::string name;
  Surface scan;                // as read back from a file (normals estimated by the reader)
  Eigen::Isometry3d to_world;  // scanner frame -> object frame
  /// What `align` gets: read with the scanner at the origin when it is known (virtual scans).
  Surface for_alignment;
};

struct Scores {
  std::vector<double> resemblance_pos, resemblance_neg, verified_pos, verified_neg, fit_pos,
      fit_neg, checked_pos, checked_neg, registered_pos, registered_neg, aligned_pos, aligned_neg;
  std::vector<double> rotation_errors, translation_errors;  // degrees, % of the diagonal
  double seconds = 0;
  std::size_t pairs = 0;
};

struct Settings {
  double delta = 0.011, rho = 0.075, tolerance = 2.0, angle = 25, overlap_radius = 0.005;
  int m = 1000;
  bool print_pairs = false, subtract_chance = false, register_pairs = false;
  std::string signature = "quantised", beta = "angle";
  int projection_bits = 12;
};

using fixtures::rotation_degrees;

/// Share of `from` (every point, or about 2000 evenly taken) that `motion` brings within `radius`
/// of a point of `grid`: the fit of the clouds themselves at the verified motion.
double fit_at_motion(const std::vector<Eigen::Vector3d>& from, const Eigen::Matrix4d& motion,
                     const PointGrid& grid, double radius) {
  const std::size_t stride = std::max<std::size_t>(1, from.size() / 2000);
  std::size_t hits = 0, total = 0;
  for (std::size_t k = 0; k < from.size(); k += stride, ++total) {
    bool hit = false;
    grid.visit_ball(motion.topLeftCorner<3, 3>() * from[k] + motion.topRightCorner<3, 1>(), radius,
                    [&](int, double) { hit = true; });
    hits += hit;
  }
  return total ? static_cast<double>(hits) / total : 0.0;
}

/// Scores every pair of `clouds` (of one object, diagonal `diagonal`).
Scores score_object(const std::vector<PosedCloud>& clouds, double diagonal, const Settings& s) {
  ParameterRequest request;
  request.delta = s.delta * diagonal;
  request.rho = s.rho * diagonal;
  request.base.m = s.m;
  request.base.signature.code = signature_code_from_string(s.signature);
  request.base.signature.projection_bits = s.projection_bits;
  request.base.spin.beta = spin_beta_from_string(s.beta);
  const FingerprintParams params = resolve_parameters(request, diagonal);
  std::vector<Fingerprint> fps(clouds.size());
  std::vector<std::vector<Eigen::Vector3d>> world(clouds.size());
  tbb::parallel_for(std::size_t{0}, clouds.size(), [&](std::size_t i) {
    fps[i] = fingerprint_surface(clouds[i].scan, params);
    world[i] = transformed(clouds[i].scan, clouds[i].to_world.matrix()).vertices;
  });
  const double fit_radius = s.tolerance * params.sampling.delta;
  std::vector<PointGrid> grids;
  std::vector<Surface> surfaces;
  for (const PosedCloud& c : clouds)
    grids.emplace_back(c.scan.vertices, fit_radius), surfaces.push_back(c.scan);
  RegistrationOptions registration;  // as `align` registers them
  registration.voxel_size = default_voxel_size(surfaces);
  VerifyOptions verify;
  verify.tolerance = s.tolerance * params.sampling.delta;
  verify.max_normal_angle_deg = s.angle;
  verify.subtract_chance = s.subtract_chance;
  // With --registered: every pair registered as `align` registers it (ICP from the verified
  // motion, else FPFH + RANSAC), the fitness if it passes: what a full registration per pair says.
  std::vector<std::vector<double>> registered(clouds.size(),
                                              std::vector<double>(clouds.size(), NAN));
  if (s.register_pairs) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < clouds.size(); ++i)
      for (std::size_t j = i + 1; j < clouds.size(); ++j) pairs.push_back({i, j});
    tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
      const auto [i, j] = pairs[k];
      const VerifiedOverlap v = verify_overlap(fps[i], fps[j], verify);
      std::optional<Eigen::Matrix4d> guess;
      if (v.inliers >= kMinMotionInliers) guess = v.a_to_b;
      const PairRegistration r =
          register_pair(clouds[i].scan, clouds[j].scan, {}, {}, registration, guess);
      registered[i][j] = r.accepted ? r.fitness : 0.0;
    });
  }
  // The scans aligned as `shapeprint align` aligns them, and each pair's overlap in those poses.
  std::vector<std::vector<double>> after_align;
  {
    ParameterRequest preset;
    make_alignment_preset(preset);
    const FingerprintParams align_params = resolve_parameters(preset, reference_diagonal(surfaces));
    std::vector<Surface> scans;
    for (const PosedCloud& c : clouds) scans.push_back(c.for_alignment);
    std::vector<Fingerprint> align_fps(scans.size());
    tbb::parallel_for(std::size_t{0}, scans.size(), [&](std::size_t i) {
      align_fps[i] = fingerprint_surface(scans[i], align_params);
    });
    AlignmentOptions options;
    options.registration = registration;
    after_align = align_scans(scans, align_fps, options).overlaps;
  }
  Scores out;
  for (std::size_t i = 0; i < clouds.size(); ++i)
    for (std::size_t j = i + 1; j < clouds.size(); ++j) {
      const double radius = s.overlap_radius * diagonal;
      const double o = std::min(fixtures::overlap_fraction(world[i], world[j], radius),
                                fixtures::overlap_fraction(world[j], world[i], radius));
      const auto start = std::chrono::steady_clock::now();
      const VerifiedOverlap v = verify_overlap(fps[i], fps[j], verify);
      out.seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++out.pairs;
      const double r = v.resemblance.resemblance;
      const Eigen::Matrix4d truth = (clouds[j].to_world.inverse() * clouds[i].to_world).matrix();
      if (s.print_pairs)
        std::printf(
            "  %s %s overlap %.3f resemblance %.3f matches %zu inliers %zu verified %.3f "
            "rotation error %.1f deg\n",
            clouds[i].name.c_str(), clouds[j].name.c_str(), o, r, v.matches, v.inliers, v.verified,
            rotation_degrees(truth.topLeftCorner<3, 3>().transpose() *
                             v.a_to_b.topLeftCorner<3, 3>()));
      const double fit =
          v.inliers < kMinMotionInliers
              ? 0.0
              : std::min(fit_at_motion(clouds[i].scan.vertices, v.a_to_b, grids[j], fit_radius),
                         fit_at_motion(clouds[j].scan.vertices, v.a_to_b.inverse(), grids[i],
                                       fit_radius));
      // ICP from the verified motion and `align`'s acceptance test: the fitness if it passes.
      double checked = 0;
      if (v.inliers >= kMinMotionInliers) {
        const PairRegistration c =
            check_guess(clouds[i].scan, clouds[j].scan, registration, v.a_to_b);
        if (c.accepted) checked = c.fitness;
      }
      if (o >= 0.3) {
        out.resemblance_pos.push_back(r), out.verified_pos.push_back(v.verified);
        out.checked_pos.push_back(checked);
        out.registered_pos.push_back(registered[i][j]);
        out.aligned_pos.push_back(std::min(after_align[i][j], after_align[j][i]));
        out.fit_pos.push_back(fit);
        if (v.inliers >= kMinMotionInliers) {
          const Eigen::Matrix3d d =
              truth.topLeftCorner<3, 3>().transpose() * v.a_to_b.topLeftCorner<3, 3>();
          out.rotation_errors.push_back(rotation_degrees(d));
          out.translation_errors.push_back(
              100 * (v.a_to_b.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm() /
              diagonal);
        }
      }
      if (o < 0.05)
        out.resemblance_neg.push_back(r), out.verified_neg.push_back(v.verified),
            out.fit_neg.push_back(fit), out.checked_neg.push_back(checked),
            out.registered_neg.push_back(registered[i][j]),
            out.aligned_neg.push_back(std::min(after_align[i][j], after_align[j][i]));
    }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// Writes each virtual scan to a PLY file and reads it back, as a user's scans would arrive.
std::vector<PosedCloud> scanned(const Surface& mesh, const fs::path& dir) {
  std::vector<PosedCloud> out;
  for (fixtures::VirtualScan& v : fixtures::virtual_scans(mesh, {})) {
    const std::string path = (dir / (v.name + ".ply")).string();
    write_surface(v.scan, path);
    ReadOptions scanner_at_origin;  // the scan is in its scanner's frame
    scanner_at_origin.viewpoint = Eigen::Vector3d::Zero();
    out.push_back({v.name, read_surface(path), v.to_world, read_surface(path, scanner_at_origin)});
  }
  return out;
}

Eigen::Vector3d colour(int category) {
  const auto c = categorical_colour(category);
  return {c[0], c[1], c[2]};
}

/// Pictures for docs/accuracy.md: one virtual scan set in its true poses, coloured by view; and
/// two overlapping bunny scans in their true poses with their matched shingle centres drawn as
/// small balls, red where one rigid motion explains them (verified), orange elsewhere.
void write_pictures(const std::string& dir, const std::vector<PosedCloud>& virtual_set,
                    const std::vector<PosedCloud>& bunny, double bunny_diagonal,
                    const Settings& s) {
  std::vector<Eigen::Vector3d> points, colours;
  std::vector<std::pair<std::string, Eigen::Vector3d>> legend;
  for (std::size_t i = 0; i < virtual_set.size(); ++i) {
    for (const Eigen::Vector3d& p : virtual_set[i].scan.vertices)
      points.push_back(virtual_set[i].to_world * p), colours.push_back(colour(int(i)));
    legend.push_back({virtual_set[i].name, colour(int(i))});
  }
  write_point_render_png(dir + "/virtual_scans.png", "virtual scans in their true poses", points,
                         colours, legend);

  const PosedCloud *a = nullptr, *b = nullptr;
  for (const PosedCloud& c : bunny) {
    if (c.name == "bun000") a = &c;
    if (c.name == "bun045") b = &c;
  }
  if (!a || !b) return;
  ParameterRequest request;
  request.delta = s.delta * bunny_diagonal;
  request.rho = s.rho * bunny_diagonal;
  request.base.m = s.m;
  const FingerprintParams params = resolve_parameters(request, bunny_diagonal);
  const Fingerprint fa = fingerprint_surface(a->scan, params),
                    fb = fingerprint_surface(b->scan, params);
  const OverlapHints hints = overlap_hints(fa, fb);
  VerifyOptions verify;
  verify.tolerance = s.tolerance * params.sampling.delta;
  const VerifiedOverlap v = verify_matches(hints, verify);
  std::vector<bool> inlier(hints.matches.size(), false);
  for (std::size_t k : v.inlier_matches) inlier[k] = true;
  points.clear(), colours.clear();
  const Eigen::Vector3d grey(0.72, 0.72, 0.72), blue(0.55, 0.7, 0.9), red(0.85, 0.1, 0.1),
      orange(0.98, 0.7, 0.3);
  for (const Eigen::Vector3d& p : a->scan.vertices)
    points.push_back(a->to_world * p), colours.push_back(grey);
  for (const Eigen::Vector3d& p : b->scan.vertices)
    points.push_back(b->to_world * p), colours.push_back(blue);
  // Each centre as a small ball of points, so it shows among the scans' 80,000.
  const double r = 0.4 * params.sampling.delta;
  for (std::size_t k = 0; k < hints.matches.size(); ++k) {
    const MatchedShingle& m = hints.matches[k];
    for (const Eigen::Vector3d& c : {Eigen::Vector3d(a->to_world * m.centre_a.cast<double>()),
                                     Eigen::Vector3d(b->to_world * m.centre_b.cast<double>())})
      for (int x = -3; x <= 3; ++x)
        for (int y = -3; y <= 3; ++y)
          for (int z = -3; z <= 3; ++z) {
            const Eigen::Vector3d d(x, y, z);
            if (d.norm() > 3) continue;
            points.push_back(c + r / 3 * d);
            colours.push_back(inlier[k] ? red : orange);
          }
  }
  write_point_render_png(
      dir + "/bunny_verified_matches.png",
      "bun000 (grey) and bun045 (blue) in their true poses: matched shingle centres", points,
      colours,
      {{"verified (" + std::to_string(v.inliers) + " pairs)", red},
       {"other matches (" + std::to_string(hints.matches.size() - v.inliers) + ")", orange}});
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app("verified overlap against the true overlap of virtual and real range scans");
  Settings s;
  std::vector<std::string> meshes = {"retrieval/shrec07_watertight/airplane_061.off",
                                     "retrieval/shrec07_watertight/ant_081.off",
                                     "retrieval/shrec07_watertight/bust_301.off",
                                     "retrieval/shrec07_watertight/cup_033.off",
                                     "retrieval/shrec07_watertight/fish_224.off",
                                     "retrieval/shrec07_watertight/fourleg_386.off",
                                     "retrieval/shrec07_watertight/hand_184.off",
                                     "retrieval/shrec07_watertight/human_001.off",
                                     "retrieval/shrec07_watertight/octopus_121.off",
                                     "retrieval/shrec07_watertight/teddy_162.off",
                                     "articulated/sumner_horse/horse_ref.obj",
                                     "articulated/tosca/cat0.off"};
  bool bunny = true;
  app.add_option("--meshes", meshes, "meshes, relative to the data folder");
  app.add_option("--delta", s.delta, "sample spacing, fraction of the diagonal");
  app.add_option("--rho", s.rho, "shingle radius, fraction of the diagonal");
  app.add_option("--m", s.m, "fingerprint length");
  app.add_option("--tolerance", s.tolerance, "verification tolerance, in delta");
  app.add_option("--angle", s.angle, "verification normal tolerance, degrees");
  app.add_option("--bunny", bunny, "also the real bunny scans");
  app.add_flag("--pairs", s.print_pairs, "print every pair");
  app.add_flag("--registered", s.register_pairs,
               "also register every pair as align does (slow): column AUC registered fit");
  app.add_option("--signature", s.signature, "quantised or sign-projections");
  app.add_option("--projection-bits", s.projection_bits, "bits of a sign-projections signature");
  app.add_option("--spin-beta", s.beta, "angle (the paper's) or height (Johnson's)");
  std::string png_dir;
  app.add_option("--png-dir", png_dir,
                 "write virtual_scans.png and bunny_verified_matches.png here");
  app.add_option("--subtract-chance", s.subtract_chance,
                 "subtract the shuffled matches' consensus");
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) {
    std::fprintf(stderr, "overlap: shared data missing (set SHAPEPRINT_DATA)\n");
    return 1;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("shapeprint-overlap-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::printf(
      "delta %.4g, rho %.4g (fractions of the diagonal), m %d, tolerance %.3g delta, "
      "normals %.3g deg\n\n",
      s.delta, s.rho, s.m, s.tolerance, s.angle);
  std::printf(
      "| object | scans | pairs >= 0.3 / < 0.05 | AUC resemblance | AUC verified | "
      "AUC clouds' fit at the verified motion | AUC checked fit (ICP + acceptance test) | "
      "AUC registered fit | AUC overlap after align | median rotation error deg | median "
      "translation error %% | ms per "
      "pair |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> aucs_r, aucs_v, aucs_f, aucs_c, aucs_g, aucs_a;
  auto report = [&](const std::string& name, std::size_t scans, const Scores& sc) {
    const double ar = roc_auc(sc.resemblance_pos, sc.resemblance_neg);
    const double av = roc_auc(sc.verified_pos, sc.verified_neg);
    const double af = roc_auc(sc.fit_pos, sc.fit_neg);
    const double ac = roc_auc(sc.checked_pos, sc.checked_neg);
    const double ag = s.register_pairs ? roc_auc(sc.registered_pos, sc.registered_neg) : NAN;
    const double aa = roc_auc(sc.aligned_pos, sc.aligned_neg);
    std::printf(
        "| %s | %zu | %zu / %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f | %.3f |\n",
        name.c_str(), scans, sc.resemblance_pos.size(), sc.resemblance_neg.size(), ar, av, af, ac,
        ag, aa, median(sc.rotation_errors), median(sc.translation_errors),
        1e3 * sc.seconds / std::max<std::size_t>(1, sc.pairs));
    std::fflush(stdout);
    return std::make_tuple(ar, av, af, ac, ag, aa);
  };
  std::vector<PosedCloud> first_set;
  for (const std::string& relative : meshes) {
    const Surface mesh = read_surface(data + "/" + relative);
    const std::vector<PosedCloud> clouds = scanned(mesh, dir);
    if (first_set.empty()) first_set = clouds;
    const auto [ar, av, af, ac, ag, aa] =
        report(fs::path(relative).stem().string(), clouds.size(),
               score_object(clouds, bounding_box_diagonal(mesh), s));
    // NaN: no negative pairs
    if (!std::isnan(ar))
      aucs_r.push_back(ar), aucs_v.push_back(av), aucs_f.push_back(af), aucs_c.push_back(ac),
          aucs_g.push_back(ag), aucs_a.push_back(aa);
  }
  double mean_r = 0, mean_v = 0, mean_f = 0, mean_c = 0, mean_g = 0, mean_a = 0;
  for (std::size_t k = 0; k < aucs_r.size(); ++k)
    mean_r += aucs_r[k], mean_v += aucs_v[k], mean_f += aucs_f[k], mean_c += aucs_c[k],
        mean_g += aucs_g[k], mean_a += aucs_a[k];
  const double sets = static_cast<double>(aucs_r.size());
  if (!aucs_r.empty())
    std::printf(
        "| mean over the %zu virtual sets with both kinds of pairs | | | %.3f | %.3f | %.3f | %.3f "
        "| %.3f | %.3f | | | |\n",
        aucs_r.size(), mean_r / sets, mean_v / sets, mean_f / sets, mean_c / sets, mean_g / sets,
        mean_a / sets);
  if (bunny) {
    const Surface full = read_surface(data + "/bunny/reconstruction/bun_zipper.ply");
    std::vector<PosedCloud> clouds;
    for (auto& p : fixtures::bunny_scans(data))
      clouds.push_back({p.name, p.scan, p.to_world, p.scan});
    report("bunny (real scans)", clouds.size(),
           score_object(clouds, bounding_box_diagonal(full), s));
    if (!png_dir.empty())
      write_pictures(png_dir, first_set, clouds, bounding_box_diagonal(full), s);
  }
  fs::remove_all(dir);
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
