// Overlap hints and automatic alignment on the Stanford bunny scans, against ground truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "scratch.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_scan_poses.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"
#include "virtual_scanner.h"

using namespace shapeprint;
namespace fs = std::filesystem;

namespace {

FingerprintParams scan_params() {
  ParameterRequest r;
  r.delta = 0.003;
  r.rho = 0.02;
  return resolve_parameters(r, 1.0);
}

/// One scan of bun.conf with its ground-truth pose (reading all ten takes long).
fixtures::PosedScan scan(const std::string& conf, const std::string& name) {
  for (const ScanPose& pose : read_scan_poses(conf))
    if (fs::path(pose.file).stem() == name)
      return {name, read_surface((fs::path(conf).parent_path() / pose.file).string()),
              pose.to_world};
  throw std::runtime_error("no scan " + name);
}

using fixtures::rotation_degrees;

using fixtures::CliRun;
CliRun run(const std::string& args) { return fixtures::run_cli(SHAPEPRINT_CLI, args); }

}  // namespace

TEST(OverlapHints, MatchedShinglesOfOverlappingScansCorrespondFarAboveChance) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const auto a = scan(conf, "bun000"), b = scan(conf, "bun045");
  const FingerprintParams p = scan_params();
  const OverlapHints hints =
      overlap_hints(fingerprint_surface(a.scan, p), fingerprint_surface(b.scan, p));
  ASSERT_GT(hints.matches.size(), 50u);
  // In the true common frame, the two centres of a matched pair lie within rho of each other far
  // more often than the centres of unrelated pairs (the same centres, paired off by a shift).
  const std::size_t n = hints.matches.size();
  auto share_close = [&](std::size_t shift) {
    std::size_t close = 0;
    for (std::size_t i = 0; i < n; ++i)
      close += (a.to_world * hints.matches[i].centre_a.cast<double>() -
                b.to_world * hints.matches[(i + shift) % n].centre_b.cast<double>())
                   .norm() < p.shingles.rho;
    return static_cast<double>(close) / n;
  };
  const double matched = share_close(0);
  double chance = 0;
  for (std::size_t shift = 1; shift <= 20; ++shift) chance += share_close(shift * n / 21) / 20;
  RecordProperty("matched_within_rho", std::to_string(matched));
  RecordProperty("chance_within_rho", std::to_string(chance));
  EXPECT_GT(matched, 3 * chance) << "matched " << matched << ", chance " << chance;

  // The geometrically consistent ones are nearly all true correspondences.
  const std::vector<MatchedShingle> kept = consistent_matches(hints.matches, p.shingles.rho / 2);
  std::size_t kept_close = 0;
  for (const MatchedShingle& m : kept)
    kept_close +=
        (a.to_world * m.centre_a.cast<double>() - b.to_world * m.centre_b.cast<double>()).norm() <
        p.shingles.rho;
  RecordProperty("consistent", std::to_string(kept.size()));
  RecordProperty("consistent_within_rho", std::to_string(double(kept_close) / kept.size()));
  EXPECT_GE(kept.size(), 10u);
  EXPECT_GT(static_cast<double>(kept_close) / kept.size(), 0.9);
}

TEST(MergeFingerprints, IsTheElementwiseMinimumWithLocationsMoved) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const std::string dir = fs::path(conf).parent_path().string();
  const FingerprintParams p = scan_params();
  const Fingerprint a = fingerprint_surface(read_surface(dir + "/bun000.ply"), p);
  const Fingerprint b = fingerprint_surface(read_surface(dir + "/bun045.ply"), p);
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift(0, 3) = 1.0;
  const Fingerprint m = merge_fingerprints(a, b, shift);
  for (std::size_t j = 0; j < m.entries.size(); ++j) {
    const MinHashEntry& x = a.entries[j];
    const MinHashEntry& y = b.entries[j];
    EXPECT_EQ(m.entries[j].rank, std::min(x.rank, y.rank));
    if (y.rank < x.rank) {
      EXPECT_FLOAT_EQ(m.entries[j].centre.x(), y.centre.x() + 1.0f);
    }
  }
  // The union resembles each part at least as much as the parts resemble each other.
  const double ab = estimate_resemblance(a, b).resemblance;
  EXPECT_GE(estimate_resemblance(m, a).resemblance, ab);
  EXPECT_GE(estimate_resemblance(m, b).resemblance, ab);
}

TEST(RegisterPair, FindsTheTrueMotionOfOverlappingScansAndRefusesUnrelatedOnes) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  const fixtures::PosedScan a = scan(conf, "bun000"), b = scan(conf, "bun045");
  const std::vector<Surface> pair = {b.scan, a.scan};
  RegistrationOptions options;
  options.voxel_size = default_voxel_size(pair);
  const double diagonal = reference_diagonal(pair);
  const Eigen::Matrix4d truth = (a.to_world.inverse() * b.to_world).matrix();  // b into a's frame
  auto error = [&](const Eigen::Matrix4d& m) {
    return std::make_pair(
        rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>()),
        (truth.topRightCorner<3, 1>() - m.topRightCorner<3, 1>()).norm() / diagonal);
  };

  const PairRegistration found = register_pair(b.scan, a.scan, {}, {}, options);
  ASSERT_TRUE(found.accepted) << "fitness " << found.fitness << ", rmse " << found.rmse;
  EXPECT_FALSE(found.used_guess);
  const auto [rotation, translation] = error(found.source_to_target);
  EXPECT_LT(rotation, 2.0);
  EXPECT_LT(translation, 0.01);

  // From a guess near the truth, ICP alone is accepted and lands on the same motion.
  Eigen::Matrix4d guess = truth;
  guess.topRightCorner<3, 1>() += Eigen::Vector3d(0.002, -0.001, 0.001);
  const PairRegistration refined = register_pair(b.scan, a.scan, {}, {}, options, guess);
  ASSERT_TRUE(refined.accepted);
  EXPECT_TRUE(refined.used_guess);
  EXPECT_LT(error(refined.source_to_target).first, 2.0);
  EXPECT_LT(error(refined.source_to_target).second, 0.01);

  // A cup at the bunny's size shares no surface with the scan: no registration passes.
  Surface cup = normalized(read_surface(cup_path), Normalization::Diagonal);
  for (Eigen::Vector3d& v : cup.vertices) v *= diagonal;
  EXPECT_FALSE(register_pair(as_oriented_cloud(cup), a.scan, {}, {}, options).accepted);
}

namespace {

/// Points of the surface x(theta, z) = radius(theta, z) (cos theta, sin theta, 0) + (0, 0, z)
/// for theta in [first, last] (radians) and z in [0, 1], about 0.01 apart, with outward normals.
template <class Radius>
Surface patch_about_the_z_axis(double first, double last, Radius radius) {
  auto at = [&](double t, double z) {
    return Eigen::Vector3d(radius(t, z) * std::cos(t), radius(t, z) * std::sin(t), z);
  };
  Surface cloud;
  constexpr double step = 0.01, h = 1e-6;
  for (double t = first; t <= last; t += step)
    for (double z = 0; z <= 1; z += step) {
      const Eigen::Vector3d n =
          ((at(t + h, z) - at(t - h, z)).cross(at(t, z + h) - at(t, z - h))).normalized();
      cloud.vertices.push_back(at(t, z));
      cloud.normals.push_back(n);
    }
  return cloud;
}

}  // namespace

TEST(RegisterPair, TwoPatchesThatCanSlideOnEachOtherAreRefusedAsUndetermined) {
  // Two views of a surface of revolution overlap well in their true pose, and in every pose
  // turned about its axis or moved along it: no test of fit can say which is right.
  RegistrationOptions o;
  o.voxel_size = 0.02;
  const Eigen::Matrix4d same = Eigen::Matrix4d::Identity();
  auto cylinder = [](double, double) { return 1.0; };
  const Surface a = patch_about_the_z_axis(0.0, 1.6, cylinder);
  const Surface b = patch_about_the_z_axis(0.5, 2.1, cylinder);
  const PairRegistration sliding = check_guess(a, b, o, same);
  EXPECT_GT(sliding.fitness, 0.6);
  EXPECT_LT(sliding.stability, 0.1 * o.min_stability);
  EXPECT_FALSE(sliding.accepted);
  RegistrationOptions lax = o;
  lax.min_stability = 0;
  EXPECT_TRUE(check_guess(a, b, lax, same).accepted);
  // Bumps on the same cylinder hold the pose.
  auto bumpy = [](double t, double z) { return 1.0 + 0.1 * std::sin(6 * t) * std::sin(6 * z); };
  const PairRegistration held = check_guess(patch_about_the_z_axis(0.0, 1.6, bumpy),
                                            patch_about_the_z_axis(0.5, 2.1, bumpy), o, same);
  EXPECT_GT(held.stability, 2 * o.min_stability);
  EXPECT_TRUE(held.accepted);
  EXPECT_LT(rotation_degrees(held.source_to_target.topLeftCorner<3, 3>()), 0.5);
}

TEST(AlignCli, JoinsAllBunnyScansWithinTwoDegreesAndOnePercent) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper.ply");
  const std::vector<ScanPose> all = read_scan_poses(conf);
  auto name = [](const ScanPose& s) { return fs::path(s.file).stem().string(); };
  std::string files;
  for (const auto& s : all) (files += ' ') += (fs::path(conf).parent_path() / s.file).string();
  const fs::path out = fixtures::scratch_dir() / "aligned";
  const CliRun r = run("align" + files + " -o " + out.string() + " --json -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto result = nlohmann::json::parse(r.out);
  ASSERT_EQ(result["components"].size(), 1u) << result["components"].dump();
  const std::size_t n = all.size();
  EXPECT_LE(result["registrations"].get<double>(), 1.5 * (n - 1));
  RecordProperty("registrations", result["registrations"].get<int>());

  const double diagonal = bounding_box_diagonal(read_surface(mesh));
  auto matrix = [&](const std::string& name) {
    Eigen::Matrix4d m;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m(i, j) = result["transforms"][name][i][j];
    return m;
  };
  const Eigen::Matrix4d first = matrix(name(all[0]));
  double worst_rotation = 0, worst_translation = 0;
  for (const auto& s : all) {
    const Eigen::Matrix4d est = first.inverse() * matrix(name(s));
    const Eigen::Matrix4d truth = (all[0].to_world.inverse() * s.to_world).matrix();
    const double rotation =
        rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>());
    const double translation =
        (est.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm() / diagonal;
    EXPECT_LE(rotation, 2.0) << name(s);
    EXPECT_LE(translation, 0.01) << name(s);
    worst_rotation = std::max(worst_rotation, rotation);
    worst_translation = std::max(worst_translation, translation);
  }
  RecordProperty("worst_rotation_degrees", std::to_string(worst_rotation));
  RecordProperty("worst_translation_of_diagonal", std::to_string(worst_translation));

  // The overlap of every pair in the poses found, against the same share in the true poses.
  std::vector<std::vector<Eigen::Vector3d>> world;
  for (const auto& s : all)
    world.push_back(
        transformed(read_surface((fs::path(conf).parent_path() / s.file).string()).vertices,
                    s.to_world.matrix()));
  const double voxel = result["voxel"].get<double>();
  double worst_overlap = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double reported = result["overlaps"][name(all[i])][name(all[j])].get<double>();
      const double truth = fixtures::overlap_fraction(world[i], world[j], voxel);
      EXPECT_NEAR(reported, truth, 0.1) << name(all[i]) << " on " << name(all[j]);
      worst_overlap = std::max(worst_overlap, std::abs(reported - truth));
    }
  RecordProperty("worst_overlap_error", std::to_string(worst_overlap));
  EXPECT_TRUE(fs::exists(out / "component_1.ply"));
  EXPECT_TRUE(fs::exists(out / "aligned.png"));
  std::ifstream log(out / "log.tsv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header,
            "attempt\tsource\ttarget\tvia\tresemblance\tverified\thints\tstart\tfitness\trmse\t"
            "normal_agreement\tstability\tfree_space\taccepted");
  std::size_t rows = 0;
  for (std::string line; std::getline(log, line); ++rows)
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), 13) << line;
  EXPECT_EQ(rows, result["registrations"].get<std::size_t>());
}

TEST(AlignCli, BadInputIsReportedAndUnjoinableScansAreTheirOwnComponents) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/scans/bun000.ply");
  SHAPEPRINT_REQUIRE_DATA(cup, "retrieval/shrec07_watertight/cup_033.off");
  const fs::path dir = fixtures::scratch_dir();
  fs::create_directories(dir);
  CliRun one = run("align " + a + " -o " + dir.string());
  EXPECT_NE(one.status, 0);
  EXPECT_NE(one.err.find("at least two"), std::string::npos) << one.err;

  const std::string tiny = (dir / "tiny.xyz").string();
  {
    std::ofstream f(tiny);
    for (int i = 0; i < 20; ++i) f << i * 0.001 << " " << (i % 5) * 0.001 << " 0\n";
  }
  CliRun small = run("align " + a + " " + tiny + " -o " + dir.string());
  EXPECT_NE(small.status, 0);
  EXPECT_NE(small.err.find(tiny), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("at least 100"), std::string::npos) << small.err;

  // A bunny scan and a cup share nothing: both are listed, each its own component.
  CliRun apart = run("align " + a + " " + cup + " -o " + dir.string() + " --json -q");
  ASSERT_EQ(apart.status, 0) << apart.err;
  const auto result = nlohmann::json::parse(apart.out);
  EXPECT_EQ(result["components"].size(), 2u);
  EXPECT_TRUE(result["transforms"].contains("bun000"));
  EXPECT_TRUE(result["transforms"].contains("cup_033"));
}

namespace {

/// Ten virtual scans of a mesh, each read back from a file as a user's scans would be, with
/// their fingerprints at `align`'s parameters and their ground-truth poses.
struct VirtualSet {
  Surface mesh;
  std::vector<Surface> scans;
  std::vector<Eigen::Isometry3d> truth;
  std::vector<Fingerprint> fingerprints;
  AlignmentOptions options;

  explicit VirtualSet(const std::string& path) : mesh(read_surface(path)) {
    const fs::path dir = fixtures::scratch_dir();
    fs::create_directories(dir);
    ReadOptions scanner_at_origin;
    scanner_at_origin.viewpoint = Eigen::Vector3d::Zero();
    for (const auto& v : fixtures::virtual_scans(mesh, {})) {
      const std::string file = (dir / (v.name + ".ply")).string();
      write_surface(v.scan, file);
      scans.push_back(read_surface(file, scanner_at_origin));
      truth.push_back(v.to_world);
    }
    fs::remove_all(dir);
    const double reference = reference_diagonal(scans);
    ParameterRequest request;
    make_alignment_preset(request);
    const FingerprintParams p = resolve_parameters(request, reference);
    for (const Surface& x : scans) fingerprints.push_back(fingerprint_surface(x, p));
    options.registration.voxel_size = 0.01 * reference;
  }

  /// The scans aligned with `options`.
  ScanAlignment align() const { return align_scans(scans, fingerprints, options); }

  /// `a` joins every scan in one component, each pose within 2 degrees and 1 % of the mesh's
  /// diagonal of the truth.
  void expect_joined_in_true_poses(const ScanAlignment& a) const {
    ASSERT_EQ(a.components.size(), 1u);
    const double diagonal = bounding_box_diagonal(mesh);
    for (std::size_t i = 1; i < scans.size(); ++i) {
      const Eigen::Matrix4d est = a.to_common[i];
      const Eigen::Matrix4d want = (truth[0].inverse() * truth[i]).matrix();
      EXPECT_LT(
          rotation_degrees(want.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>()), 2.0)
          << i;
      EXPECT_LT((est.topRightCorner<3, 1>() - want.topRightCorner<3, 1>()).norm(), 0.01 * diagonal)
          << i;
    }
  }

  /// The set joins in its true poses with `options`, and once `without` has changed them some
  /// pose ends more than `degrees` off: what `without` turns off is what keeps the set right.
  template <class Change>
  void expect_needed(Change&& without, double degrees) {
    expect_joined_in_true_poses(align());
    without(options);
    EXPECT_GT(worst_rotation_degrees(align()), degrees);
  }

  /// The largest rotation error of a scan's pose relative to the first scan of its component.
  double worst_rotation_degrees(const ScanAlignment& a) const {
    double worst = 0;
    for (const auto& c : a.components)
      for (int i : c)
        worst =
            std::max(worst, rotation_degrees(a.to_common[i].topLeftCorner<3, 3>().transpose() *
                                             (truth[c.front()].inverse() * truth[i]).rotation()));
    return worst;
  }
};

}  // namespace

TEST(AlignScans, VirtualScansOfAMeshJoinInTheirTruePosesTheSameWayOnEveryRun) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const VirtualSet set(path);
  const auto& [mesh, scans, truth, fps, base] = set;
  AlignmentOptions options = base;
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_LE(a.attempts.size(), 14u);  // the default budget: ceil(1.5 (n - 1))
  // Most registrations start from the fingerprints' verified motion, none needs all pairs.
  EXPECT_GE(std::count_if(a.attempts.begin(), a.attempts.end(),
                          [](const auto& t) { return t.result.used_guess; }),
            5);
  const ScanAlignment again = align_scans(scans, fps, options);
  EXPECT_EQ(again.components, a.components);
  ASSERT_EQ(again.attempts.size(), a.attempts.size());
  for (std::size_t i = 0; i < scans.size(); ++i) EXPECT_EQ(again.to_common[i], a.to_common[i]);

  // The budget is a hard limit.
  options.max_registrations = 3;
  EXPECT_EQ(align_scans(scans, fps, options).attempts.size(), 3u);
}

TEST(OverlapCli, WritesTheLikelyOverlapOfTwoScans) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/scans/bun000.ply");
  SHAPEPRINT_REQUIRE_DATA(b, "bunny/scans/bun180.ply");
  SHAPEPRINT_REQUIRE_DATA(c, "bunny/scans/bun045.ply");
  const fs::path dir = fixtures::scratch_dir();
  auto overlap = [&](const std::string& x, const std::string& y) {
    const CliRun r = run("overlap " + x + " " + y + " --delta 0.003 --rho 0.02 -o " + dir.string() +
                         " --json -q");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto near = overlap(a, c);  // front and front-left views: 0.90 true overlap
  ASSERT_GT(near["pairs"].size(), 0u);
  EXPECT_EQ(near["pairs"][0]["a"].size(), 3u);
  for (const auto& f : near["files"]) EXPECT_TRUE(fs::exists(f.get<std::string>())) << f;
  EXPECT_EQ(near["files"].size(), 4u);
  const auto far = overlap(a, b);  // front and back: 0.001 true overlap
  // Chance matches exist, but the overlapping pair agrees on more min-hashes.
  EXPECT_GT(near["resemblance"].get<double>(), far["resemblance"].get<double>());
  EXPECT_LE(near["consistent_pairs"].size(), near["pairs"].size());
  EXPECT_GT(near["region_fraction_a"].get<double>(), 0.0);
  EXPECT_LE(near["region_fraction_a"].get<double>(), 1.0);
  // With both clouds: ICP from the verified motion passes on the overlapping pair, not on the
  // front and back, and its pose is bun045's true pose relative to bun000.
  EXPECT_GT(near["checked"].get<double>(), 0.5);
  if (far.contains("checked")) {
    EXPECT_EQ(far["checked"].get<double>(), 0.0);
  }
  const auto poses = fixtures::bunny_scans(fixtures::data_dir());
  const auto pose = [&](const std::string& name) {
    return std::find_if(poses.begin(), poses.end(), [&](const auto& p) { return p.name == name; })
        ->to_world;
  };
  Eigen::Matrix4d moved;
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) moved(r, k) = near["checked_transform"][r][k].get<double>();
  const Eigen::Matrix4d truth = (pose("bun045").inverse() * pose("bun000")).matrix();
  EXPECT_LT(rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * moved.topLeftCorner<3, 3>()),
            2.0);

  // .fp inputs have no clouds: no check.
  const CliRun fp = run("fingerprint -q " + a + " --delta 0.003 --rho 0.02 -o " + dir.string());
  ASSERT_EQ(fp.status, 0) << fp.err;
  const auto from_fp = overlap((dir / "bun000.fp").string(), c);
  EXPECT_FALSE(from_fp.contains("checked"));
}

TEST(OverlapCli, VerifiedScoreAndTransformMatchTheGroundTruth) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const auto scans = fixtures::bunny_scans(fixtures::data_dir());
  const std::string dir = fixtures::data_dir() + "/bunny/scans/";
  const std::string params = " --delta 0.0017 --rho 0.0116 -q";  // 1.1 % and 7.5 % of the diagonal
  const CliRun r = run("overlap " + dir + "bun000.ply " + dir + "bun045.ply --json" + params);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto near = nlohmann::json::parse(r.out);
  const double verified = near["verified"];
  EXPECT_GT(verified, 0.0);
  EXPECT_LE(verified, near["resemblance"].get<double>());
  Eigen::Matrix4d est;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) est(i, j) = near["transform"][i][j];
  const auto pose = [&](const std::string& name) {
    for (const auto& s : scans)
      if (s.name == name) return s.to_world;
    throw std::runtime_error("no scan " + name);
  };
  const Eigen::Matrix4d truth = (pose("bun045").inverse() * pose("bun000")).matrix();
  EXPECT_LT(rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>()),
            5.0);

  // The matrix of the same score: symmetric, 1 on the diagonal, the pair's value as above, and
  // the front/back pair (true overlap 0.001) far below it.
  const CliRun m = run("matrix " + dir + "bun000.ply " + dir + "bun045.ply " + dir +
                       "bun180.ply --score verified --json" + params);
  ASSERT_EQ(m.status, 0) << m.err;
  const auto v = nlohmann::json::parse(m.out)["verified"];
  EXPECT_EQ(v[0][0].get<double>(), 1.0);
  EXPECT_EQ(v[0][1].get<double>(), v[1][0].get<double>());
  EXPECT_DOUBLE_EQ(v[0][1].get<double>(), verified);
  EXPECT_LT(v[0][2].get<double>(), 0.5 * verified);
  const CliRun bad = run("matrix " + dir + "bun000.ply " + dir + "bun045.ply --score nearest");
  EXPECT_NE(bad.status, 0);
}

TEST(FragmentsCli, FitsTwoPiecesOfABrokenMeshBackTogether) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_172.off");
  const Surface mesh = read_surface(path);
  const fixtures::Fracture pieces = fixtures::fractured(mesh, 0.02);
  ASSERT_GT(pieces.a.triangles.size(), 1000u);
  ASSERT_GT(pieces.b.triangles.size(), 1000u);
  const double diagonal = bounding_box_diagonal(mesh);
  const Eigen::Isometry3d move_a = fixtures::random_rigid_motion(21, diagonal);
  const Eigen::Isometry3d move_b = fixtures::random_rigid_motion(22, diagonal);
  const fs::path dir = fixtures::scratch_dir();
  fs::create_directories(dir);
  const std::string a = (dir / "piece_a.ply").string(), b = (dir / "piece_b.ply").string();
  write_surface(transformed(pieces.a, move_a.matrix()), a);
  write_surface(transformed(pieces.b, move_b.matrix()), b);

  const CliRun r = run("fragments " + a + " " + b + " --json -q -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto result = nlohmann::json::parse(r.out);
  Eigen::Matrix4d est;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) est(i, j) = result["transform"][i][j];
  const Eigen::Matrix4d truth = (move_a * move_b.inverse()).matrix();  // B's frame into A's
  const double rotation =
      rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>());
  const double translation =
      (est.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm() / diagonal;
  RecordProperty("rotation_degrees", std::to_string(rotation));
  RecordProperty("translation_of_diagonal", std::to_string(translation));
  RecordProperty("complement_resemblance",
                 std::to_string(result["complement_resemblance"].get<double>()));
  EXPECT_LE(rotation, 2.0);
  EXPECT_LE(translation, 0.01);
  RecordProperty("plain_resemblance", std::to_string(result["plain_resemblance"].get<double>()));
  EXPECT_TRUE(fs::exists(dir / "fitted.ply"));
  EXPECT_TRUE(fs::exists(dir / "fitted.png"));
}

TEST(AlignScans, AScanThatFitsOneMemberOfAGroupInAWrongPoseIsRefusedByTheOthersScanners) {
  // An ant's views: a flank laid onto the other flank turned 180 degrees fits the one scan it
  // was registered against, but puts points where the group's other scanners saw empty space.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/ant_081.off");
  VirtualSet set(path);
  // Ranked by the verified overlap alone, the groups try such a pair of single scans (with the
  // guess checks, the wrong pose never comes up on this set).
  set.options.check_guesses = false;
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  // A registration of two single scans passed every closeness test and was refused by the
  // free-space test alone.
  const RegistrationOptions& r = set.options.registration;
  EXPECT_TRUE(std::any_of(a.attempts.begin(), a.attempts.end(), [&](const auto& t) {
    return t.source_scan >= 0 && !t.result.accepted && t.result.fitness >= r.min_fitness &&
           t.result.rmse <= r.max_rmse * r.voxel_size &&
           t.result.normal_agreement >= r.min_normal_agreement &&
           t.result.free_space_violation > r.max_free_space_violation;
  }));
}

TEST(AlignScans, AThinShapeJoinsAlthoughOtherScannersSawItsFinsEdgeOn) {
  // A fish seen from above: its fins stand edge-on to some scanners, which saw past them. Their
  // points are in front of what those scanners recorded, yet no contradiction.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/fish_237.off");
  const VirtualSet set(path);
  set.expect_joined_in_true_poses(set.align());
}

TEST(AlignScans, AGuessThatFitsLittleOfTheScanLosesToAPoseThatFitsMore) {
  // Views 8 and 9 of this ant (both from above) overlap 0.74. The fingerprints' verified motion
  // lays one onto the other turned 180 degrees, its left side on its right, and ICP from there
  // passes every test while fitting only 37 % of the view; RANSAC's pose fits 65 % and is right.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/ant_092.off");
  VirtualSet set(path);
  set.scans = {set.scans[8], set.scans[9]};
  set.truth = {set.truth[8], set.truth[9]};
  set.fingerprints = {set.fingerprints[8], set.fingerprints[9]};
  const ScanAlignment a = set.align();
  ASSERT_EQ(a.attempts.size(), 1u);
  EXPECT_FALSE(a.attempts[0].result.used_guess);
  set.expect_joined_in_true_poses(a);

  // Accepting any guess that passes, as before, keeps the turned pose.
  set.options.registration.confident_fitness = 0;
  const ScanAlignment old = set.align();
  ASSERT_EQ(old.components.size(), 1u);
  EXPECT_GT(rotation_degrees(old.to_common[1].topLeftCorner<3, 3>().transpose() *
                             (set.truth[0].inverse() * set.truth[1]).rotation()),
            90.0);
}

TEST(AlignScans, PairsWhoseVerifiedMotionFitsAfterIcpAreTriedFirst) {
  // A human's front and back resemble each other as much as two neighbouring views do. Ranked
  // by the verified overlap alone, most of the budget went to such pairs, which cannot register,
  // and the ten views ended in five groups; tried first, the pairs whose verified motion passes
  // the acceptance test after ICP join all ten in the true poses.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/human_001.off");
  VirtualSet set(path);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_LE(a.attempts.size(), 14u);
  EXPECT_GT(a.guess_checks, 0u);

  set.options.check_guesses = false;
  const ScanAlignment unchecked = set.align();
  EXPECT_GT(unchecked.components.size(), 1u);
  EXPECT_EQ(unchecked.guess_checks, 0u);
}

TEST(AlignScans, EveryScanRegisteredAgainOntoAllTheOthersSitsInItsTruePose) {
  // The registrations that join this ant's views form a tree, and their errors add up along
  // it: without the polish one view ends 0.6 degrees off, which at the scanner's distance moves
  // its position by more than 1 % of the diagonal. Registered once more onto all nine others,
  // every view is within the limits, with the polish or without it.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/ant_092.off");
  VirtualSet set(path);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_EQ(a.refinement_registrations, 20u);  // 10 scans, 2 rounds
  EXPECT_GT(a.refined_poses, 15u);

  set.options.registration.polish_width = 0;
  set.expect_joined_in_true_poses(set.align());

  set.options.refinement.rounds = 0;
  const ScanAlignment tree = set.align();
  ASSERT_EQ(tree.components.size(), 1u);
  EXPECT_EQ(tree.refinement_registrations, 0u);
  const double diagonal = bounding_box_diagonal(set.mesh);
  double worst = 0;
  for (std::size_t i = 1; i < set.scans.size(); ++i) {
    const Eigen::Matrix4d want = (set.truth[0].inverse() * set.truth[i]).matrix();
    worst = std::max(
        worst,
        (tree.to_common[i].topRightCorner<3, 1>() - want.topRightCorner<3, 1>()).norm() / diagonal);
  }
  EXPECT_GT(worst, 0.01);
}

TEST(RefinePoses, PosesPerturbedByAFractionOfADegreeReturnToTheTruth) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const VirtualSet set(path);
  const std::size_t n = set.scans.size();
  std::vector<Surface> clouds;
  std::vector<Eigen::Matrix4d> start;
  std::vector<int> all;
  const double diagonal = bounding_box_diagonal(set.mesh);
  const Eigen::Vector3d centre =
      set.truth[0].inverse() *
      Eigen::Map<const Eigen::Matrix3Xd>(set.mesh.vertices[0].data(), 3,
                                         static_cast<int>(set.mesh.vertices.size()))
          .rowwise()
          .mean();
  for (std::size_t i = 0; i < n; ++i) {
    clouds.push_back(as_oriented_cloud(set.scans[i]));
    // Every scan but the first turned 0.5 degrees about the object's centre, on an axis of its
    // own, and shifted 0.2 % of the diagonal: the size of the errors a tree of registrations
    // leaves.
    const Eigen::Vector3d axis =
        Eigen::Vector3d(1.0, std::sin(1.0 + i), std::cos(2.0 * i)).normalized();
    const Eigen::Isometry3d truth = set.truth[0].inverse() * set.truth[i];
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    if (i > 0) {
      error = Eigen::Translation3d(centre) * Eigen::AngleAxisd(0.5 * M_PI / 180, axis) *
              Eigen::Translation3d(-centre + 0.002 * diagonal * axis.unitOrthogonal());
    }
    start.push_back((error * truth).matrix());
    all.push_back(static_cast<int>(i));
  }
  auto worst_degrees = [&](const std::vector<Eigen::Matrix4d>& poses) {
    double worst = 0;
    for (std::size_t i = 1; i < n; ++i) {
      const Eigen::Matrix3d want = (set.truth[0].inverse() * set.truth[i]).rotation();
      worst = std::max(worst, rotation_degrees(want.transpose() * poses[i].topLeftCorner<3, 3>()));
    }
    return worst;
  };
  ASSERT_GT(worst_degrees(start), 0.45);
  // Every scan moves at once towards the others, which are off too, so a step overshoots
  // (worst 0.54, 0.26, 0.28, 0.17 degrees after 1-4 rounds); repeated, the steps converge.
  RefinementOptions six;
  six.rounds = 6;
  const RefinedPoses refined = refine_poses(clouds, start, {all}, set.options.registration, six);
  EXPECT_EQ(refined.registrations, 6 * n);
  EXPECT_LT(worst_degrees(refined.to_common), 0.15);
  EXPECT_EQ(refined.to_common[0], Eigen::Matrix4d::Identity());
  // The same input gives the same poses, bit for bit.
  EXPECT_EQ(refine_poses(clouds, start, {all}, set.options.registration, six).to_common,
            refined.to_common);
  // Two scans keep their one registration.
  EXPECT_EQ(refine_poses(clouds, start, {{0, 1}}, set.options.registration).to_common, start);
}

TEST(AlignScans, ViewsOfACupThatCouldTurnAboutItsAxisAreNotJoinedInAWrongPose) {
  // Most views of this cup see a surface of revolution, and before the stability test they all
  // joined in one component with views turned up to 176 degrees about the axis: the turned
  // poses fitted better than the true ones. Now such pairs are refused, and what joins is right.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/cup_036.off");
  const VirtualSet set(path);
  const ScanAlignment a = set.align();
  EXPECT_LT(set.worst_rotation_degrees(a), 2.0);
  const RegistrationOptions& o = set.options.registration;
  const auto slid = std::count_if(a.attempts.begin(), a.attempts.end(), [&](const auto& t) {
    const PairRegistration& r = t.result;
    return r.fitness >= o.min_fitness && r.rmse <= o.max_rmse * o.voxel_size &&
           r.normal_agreement >= o.min_normal_agreement && r.stability < o.min_stability;
  });
  EXPECT_GE(slid, 3);
}

TEST(AlignScans, AViewOfACupTurnedSlightlyAboutItsAxisIsRefusedByTheOtherScanners) {
  // View 8 looks into this cup from above. Laid onto side views 0 and 7 turned 11 degrees about
  // the axis, it passes every closeness test and the stability test (the handle holds the pose,
  // if weakly), but then 6.7 % of its covered points lie where the side views' scanners saw
  // empty space; every right pose over the 21 virtual sets put at most 0.4 % there. Refused,
  // the view joins later, in its true pose.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/cup_033.off");
  const VirtualSet set(path);
  const ScanAlignment a = set.align();
  EXPECT_LT(set.worst_rotation_degrees(a), 2.0);
  EXPECT_TRUE(std::any_of(a.components.begin(), a.components.end(), [](const auto& c) {
    return std::count(c.begin(), c.end(), 0) && std::count(c.begin(), c.end(), 8);
  }));
}

TEST(AlignScans, TwoGroupsJoinedAcrossASeamOfLittleOverlapSitInTheirTruePoses) {
  // This cat's views form two groups of four, which meet where they overlap 0.38. Registered by
  // plain least squares, partners where one group's surface ends inside the other's pulled the
  // second group 1 degree aside, and the joint refinement only brought it to 0.67 degrees, 1.75 %
  // of the diagonal at the scanner. The polish gives those partners no weight.
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/tosca/cat0.off");
  VirtualSet set(path);
  ASSERT_GT(set.options.registration.polish_width, 0.0);
  set.expect_needed([](AlignmentOptions& o) { o.registration.polish_width = 0; }, 0.5);
}

TEST(AlignScans, APoseThatFitsLessThanAThirdOfTheScanIsRefused) {
  // Two groups of this octopus's views failed to merge, and a pair of their single scans then
  // passed every test with the octopus turned over, its arms on its arms, at a fitness of 0.29.
  // Over the 21 virtual scan sets every pose that passed below 0.3 was wrong, every right one
  // fitted 0.48 or more; on the bunny's 45 scan pairs the right ones fitted 0.354 or more.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/octopus_121.off");
  VirtualSet set(path);
  ASSERT_EQ(set.options.registration.min_fitness, 0.3);
  set.expect_needed([](AlignmentOptions& o) { o.registration.min_fitness = 0.2; }, 90.0);
}
