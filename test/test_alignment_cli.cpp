#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "scratch.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/alignment/aligned_overlaps.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/io/read_scan_poses.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;
namespace fs = std::filesystem;
using fixtures::CliRun;
using fixtures::rotation_degrees;

namespace {
CliRun run(const std::string& args) { return fixtures::run_cli(SHAPEPRINT_CLI, args); }

/// How many degrees `motion` (4 x 4 rows in JSON, moving bun000 onto bun045) turns away from the
/// ground truth's.
double bun000_onto_bun045_rotation_error(const nlohmann::json& motion) {
  const auto scans = fixtures::bunny_scans(fixtures::data_dir());
  const auto pose = [&](const std::string& name) {
    for (const auto& s : scans)
      if (s.name == name) return s.to_world;
    throw std::runtime_error("no scan " + name);
  };
  Eigen::Matrix4d est;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) est(i, j) = motion[i][j];
  const Eigen::Matrix4d truth = (pose("bun045").inverse() * pose("bun000")).matrix();
  return rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>());
}
}  // namespace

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
      // One component: the evidence of every pair is its smaller overlap in the poses found.
      const double back = result["overlaps"][name(all[j])][name(all[i])].get<double>();
      EXPECT_EQ(result["overlap_evidence"][name(all[i])][name(all[j])].get<double>(),
                std::min(reported, back));
    }
  RecordProperty("worst_overlap_error", std::to_string(worst_overlap));
  EXPECT_TRUE(fs::exists(out / "component_1.ply"));
  EXPECT_TRUE(fs::exists(out / "aligned.png"));
  std::ifstream log(out / "log.tsv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header,
            "attempt\tsource\ttarget\tvia\tresemblance\tconsensus\tverified\thints\tstart\t"
            "fitness\trmse\tnormal_agreement\tstability\tfree_space\t"
            "accepted\trefusal\tconfidence");
  std::size_t rows = 0;
  for (std::string line; std::getline(log, line); ++rows)
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), 16) << line;
  EXPECT_EQ(rows, result["registrations"].get<std::size_t>());
  // Every scan placed by joins, each with a confidence in (0, 1]; nothing is apart.
  for (const auto& s : all) {
    const double c = result["confidence"][name(s)].get<double>();
    EXPECT_GT(c, 0.0) << name(s);
    EXPECT_LE(c, 1.0) << name(s);
  }
  EXPECT_TRUE(result["apart"].empty());
  EXPECT_LE(result["registrations"].get<int>(), default_registration_budget(n));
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
  // Across components no pose says how much they overlap: the evidence is their fingerprints'
  // verified overlap, small for shapes that share nothing, and the same both ways.
  const double evidence = result["overlap_evidence"]["bun000"]["cup_033"].get<double>();
  EXPECT_LT(evidence, 0.05);
  EXPECT_EQ(result["overlap_evidence"]["cup_033"]["bun000"].get<double>(), evidence);
  EXPECT_FALSE(result["overlaps"].contains("bun000"));
  // Neither is placed, and the output says why they stayed apart.
  EXPECT_EQ(result["confidence"]["bun000"].get<double>(), 0.0);
  ASSERT_EQ(result["apart"].size(), 2u);
  for (const auto& component : result["apart"]) {
    const std::string reason = component["reason"];
    EXPECT_TRUE(reason.starts_with("refused:") || reason.starts_with("no registration")) << reason;
  }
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
  // With both clouds: ICP from the consensus motion passes on the overlapping pair, not on the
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
  const std::string dir = fixtures::data_dir() + "/bunny/scans/";
  const std::string params = " --delta 0.0017 --rho 0.0116 -q";  // 1.1 % and 7.5 % of the diagonal
  const CliRun r = run("overlap " + dir + "bun000.ply " + dir + "bun045.ply --json" + params);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto near = nlohmann::json::parse(r.out);
  // The verified overlap estimates the share of either scan on the other (0.90 in the true
  // poses; on these real scans it runs low, 0.65 when written), in a motion near the truth; the
  // consensus motion is near it too.
  const double verified = near["verified"];
  EXPECT_GT(verified, 0.5);
  EXPECT_LE(verified, 0.9 + 0.05);
  EXPECT_LT(bun000_onto_bun045_rotation_error(near["verified_transform"]), 5.0);
  EXPECT_EQ(near["verified_transform_trusted"], verified >= kTrustedMotionOverlap);
  EXPECT_GT(near["consensus"].get<double>(), 0.0);
  EXPECT_LE(near["consensus"].get<double>(), near["resemblance"].get<double>());
  EXPECT_LT(bun000_onto_bun045_rotation_error(near["transform"]), 5.0);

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

TEST(OverlapCli, RegisteredScoreIsTheFitOfAnAcceptedPoseAndZeroWithoutOne) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const std::string dir = fixtures::data_dir() + "/bunny/scans/";
  const CliRun r = run("overlap " + dir + "bun000.ply " + dir + "bun045.ply --register --json -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto near = nlohmann::json::parse(r.out);
  EXPECT_GT(near["registered"].get<double>(), 0.6);  // true overlap 0.90
  EXPECT_EQ(near["registered_refusal"], "");
  EXPECT_LT(bun000_onto_bun045_rotation_error(near["registered_transform"]), 2.0);

  // The matrix: front and back (true overlap 0.001) are refused and score 0; the pair above
  // scores as `overlap` said; symmetric with 1 on the diagonal.
  const CliRun m = run("matrix " + dir + "bun000.ply " + dir + "bun045.ply " + dir +
                       "bun180.ply --score registered --json -q");
  ASSERT_EQ(m.status, 0) << m.err;
  const auto g = nlohmann::json::parse(m.out)["registered"];
  EXPECT_EQ(g[0][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(g[0][1].get<double>(), near["registered"].get<double>());
  EXPECT_EQ(g[1][0].get<double>(), g[0][1].get<double>());
  EXPECT_EQ(g[0][2].get<double>(), 0.0);

  // Without the clouds there is nothing to register: a one-line error naming the file.
  const fs::path out = fixtures::scratch_dir();
  ASSERT_EQ(run("fingerprint -q " + dir + "bun000.ply -o " + out.string()).status, 0);
  const std::string fp = (out / "bun000.fp").string();
  const CliRun bad = run("matrix " + fp + " " + dir + "bun045.ply --score registered");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("bun000.fp"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("needs shapes"), std::string::npos) << bad.err;
  EXPECT_NE(run("overlap " + fp + " " + dir + "bun045.ply --register").status, 0);
}

TEST(OverlapCli, EvidenceIsTheOverlapMeasuredInAnAcceptedPoseElseTheVerifiedScore) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const std::string dir = fixtures::data_dir() + "/bunny/scans/";
  const CliRun r = run("overlap " + dir + "bun000.ply " + dir + "bun045.ply --register --json -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto near = nlohmann::json::parse(r.out);
  ASSERT_EQ(near["registered_refusal"], "");
  // Against the same measure in the ground-truth poses: the smaller share of either scan's
  // (voxel-downsampled) points within the ICP distance (1 voxel, 1 % of the larger diagonal) of
  // the other's.
  const fixtures::PosedScan a = fixtures::bunny_scan(conf, "bun000");
  const fixtures::PosedScan b = fixtures::bunny_scan(conf, "bun045");
  const double voxel = default_voxel_size(std::vector<Surface>{a.scan, b.scan});
  const auto shares = aligned_overlaps(
      {a.scan, b.scan}, {(b.to_world.inverse() * a.to_world).matrix(), Eigen::Matrix4d::Identity()},
      {{0, 1}}, voxel, voxel);
  const double truth = std::min(shares[0][1], shares[1][0]);
  const double measured = near["registered_overlap"].get<double>();
  RecordProperty("true_overlap", std::to_string(truth));
  RecordProperty("registered_overlap", std::to_string(measured));
  EXPECT_NEAR(measured, truth, 0.05);
  EXPECT_EQ(near["evidence"].get<double>(), measured);

  // Front and back are refused: their evidence is the fingerprints' consensus, not 0.
  const CliRun far =
      run("overlap " + dir + "bun000.ply " + dir + "bun180.ply --register --json -q");
  ASSERT_EQ(far.status, 0) << far.err;
  const auto back = nlohmann::json::parse(far.out);
  ASSERT_NE(back["registered_refusal"], "");
  EXPECT_EQ(back["registered_overlap"].get<double>(), 0.0);
  EXPECT_EQ(back["evidence"].get<double>(), back["consensus"].get<double>());

  // The matrix: the same per pair, the refused pair at its consensus, far below the
  // overlapping one; symmetric with 1 on the diagonal.
  const std::string three = dir + "bun000.ply " + dir + "bun045.ply " + dir + "bun180.ply";
  const CliRun m = run("matrix " + three + " --score evidence --json -q");
  ASSERT_EQ(m.status, 0) << m.err;
  const auto e = nlohmann::json::parse(m.out)["evidence"];
  EXPECT_EQ(e[0][0].get<double>(), 1.0);
  EXPECT_EQ(e[1][0].get<double>(), e[0][1].get<double>());
  EXPECT_DOUBLE_EQ(e[0][1].get<double>(), measured);
  EXPECT_DOUBLE_EQ(e[0][2].get<double>(), back["consensus"].get<double>());
  EXPECT_LT(e[0][2].get<double>(), 0.5 * e[0][1].get<double>());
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

  // The other order fits too, with the inverse motion: the roles are tried both ways.
  const CliRun swapped = run("fragments " + b + " " + a + " --json -q");
  ASSERT_EQ(swapped.status, 0) << swapped.err << swapped.out;
  Eigen::Matrix4d back;
  const auto other = nlohmann::json::parse(swapped.out);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) back(i, j) = other["transform"][i][j];
  EXPECT_LE(rotation_degrees(truth.topLeftCorner<3, 3>() * back.topLeftCorner<3, 3>()), 2.0);
}

TEST(FragmentsCli, PiecesThatDoNotFitSayWhichTestFailedAndWriteNoPicture) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/teddy_172.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/cup_033.off");
  const fs::path dir = fixtures::scratch_dir();
  const CliRun r = run("fragments " + a + " " + b + " -q -o " + dir.string());
  EXPECT_EQ(r.status, 1) << r.err << r.out;
  EXPECT_NE(r.err.find("the fragments do not fit: B's complement onto A was refused on "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(", A's onto B on "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "fitted.png"));
  EXPECT_FALSE(fs::exists(dir / "fitted.ply"));
}
