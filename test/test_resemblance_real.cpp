// The pipeline end to end on real meshes with the default parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "scratch.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

FingerprintParams defaults_for(const std::vector<const Surface*>& shapes) {
  return resolve_parameters(ParameterRequest{}, reference_diagonal(shapes));
}

/// The unrelated object scaled to the bunny's size, so the absolute parameters mean the same.
Surface scaled_to(const Surface& s, double diagonal) {
  Surface out = s;
  const double f = diagonal / bounding_box_diagonal(s);
  for (auto& v : out.vertices) v *= f;
  return out;
}

/// Chernoff bound of Section 4 (Equation 5): with m >= 4 ln(2/eta) / (d^2 r) the estimate lies
/// within a factor (1 +- d) of r with probability >= 1 - eta, i.e. |est - r| <= r d with
/// d = sqrt(4 ln(2/eta) / (m r)) = sqrt(4 r ln(2/eta) / m).
double chernoff_allowance(double r, int m, double eta) {
  return std::sqrt(4.0 * std::max(r, 1.0 / m) * std::log(2.0 / eta) / m);
}

}  // namespace

TEST(ResemblanceReal, RigidMotionAndReorderingKeepResemblance) {
  // The moved, reordered copy goes through a file (binary PLY written by Open3D) like a shape
  // re-saved by another program would.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  Surface bunny = read_surface(path);
  const std::string copy = (fixtures::scratch_dir() / "bunny_moved.ply").string();
  write_surface(
      fixtures::shuffled(transformed(bunny, fixtures::random_rigid_motion(99, 1.0).matrix()), 100),
      copy);
  Surface moved = read_surface(copy);
  ASSERT_EQ(moved.triangles.size(), bunny.triangles.size());
  const FingerprintParams p = defaults_for({&bunny});
  ASSERT_EQ(p.m, 1000);
  const double r =
      estimate_resemblance(fingerprint_surface(bunny, p), fingerprint_surface(moved, p))
          .resemblance;
  RecordProperty("resemblance", std::to_string(r));
  EXPECT_GE(r, 0.99);  // 1.000 measured; docs/accuracy.md promises >= 0.99
}

TEST(ResemblanceReal, CopyResavedWithSevenDigitsKeepsResemblance) {
  // A moved copy written by "another program" as ASCII OFF with 7 significant digits (float
  // precision): every coordinate is rounded, so only robustness, not exactness, keeps samples.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  Surface bunny = read_surface(path);
  Surface moved =
      fixtures::shuffled(transformed(bunny, fixtures::random_rigid_motion(5, 1.0).matrix()), 6);
  const std::string copy = (fixtures::scratch_dir() / "bunny_7digits.off").string();
  {
    std::FILE* f = std::fopen(copy.c_str(), "w");
    std::fprintf(f, "OFF\n%zu %zu 0\n", moved.vertices.size(), moved.triangles.size());
    for (const auto& v : moved.vertices) std::fprintf(f, "%.7g %.7g %.7g\n", v.x(), v.y(), v.z());
    for (const auto& t : moved.triangles) std::fprintf(f, "3 %d %d %d\n", t[0], t[1], t[2]);
    std::fclose(f);
  }
  const FingerprintParams p = defaults_for({&bunny});
  const double r = estimate_resemblance(fingerprint_surface(bunny, p),
                                        fingerprint_surface(read_surface(copy), p))
                       .resemblance;
  RecordProperty("resemblance", std::to_string(r));
  EXPECT_GE(r, 0.95);  // 0.991 measured
}

TEST(ResemblanceReal, CopiesMovedAndResavedAtFilePrecisionKeepResemblance) {
  // Moved by motions as large as the shape, reordered and rounded as a text file with 6 or 7
  // significant digits or float32 would round them: the whole-shape fingerprint must stay >= 0.95
  // (issue 33). Before algorithm 4 the development half of bench/invariance averaged 0.948 at 6
  // digits, 33 of 46 meshes above 0.95 (docs/accuracy.md).
  for (const char* relative :
       {"retrieval/shrec07_watertight/airplane_061.off", "retrieval/shrec07_watertight/cup_033.off",
        "retrieval/shrec07_watertight/human_012.off", "articulated/sumner_horse/horse_ref.obj"}) {
    SHAPEPRINT_REQUIRE_DATA(path, relative);
    const Surface mesh = read_surface(path);
    const FingerprintParams p = defaults_for({&mesh});
    const Fingerprint original = fingerprint_surface(mesh, p);
    for (std::uint64_t seed : {7, 8}) {
      const Surface moved = fixtures::shuffled(
          transformed(mesh,
                      fixtures::random_rigid_motion(seed, bounding_box_diagonal(mesh)).matrix()),
          seed);
      for (fixtures::SavedPrecision precision :
           {fixtures::SavedPrecision::Digits6, fixtures::SavedPrecision::Digits7,
            fixtures::SavedPrecision::Float32}) {
        const double r = estimate_resemblance(
                             original, fingerprint_surface(fixtures::resaved(moved, precision), p))
                             .resemblance;
        EXPECT_GE(r, 0.95) << relative << ", motion " << seed << ", "
                           << fixtures::to_string(precision);
      }
    }
  }
}

TEST(ResemblanceReal, RemeshedCopyBeatsDifferentObjects) {
  SHAPEPRINT_REQUIRE_DATA(bunny_path, "bunny/reconstruction/bun_zipper.ply");
  SHAPEPRINT_REQUIRE_DATA(teddy_path, "retrieval/shrec07_watertight/teddy_162.off");
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  Surface bunny = read_surface(bunny_path);
  const double diag = bounding_box_diagonal(bunny);
  Surface half = fixtures::decimated(bunny, 0.5);
  Surface teddy = scaled_to(read_surface(teddy_path), diag);
  Surface cup = scaled_to(read_surface(cup_path), diag);
  const FingerprintParams p = defaults_for({&bunny});
  const Fingerprint fb = fingerprint_surface(bunny, p);
  const double r_half = estimate_resemblance(fb, fingerprint_surface(half, p)).resemblance;
  const double r_teddy = estimate_resemblance(fb, fingerprint_surface(teddy, p)).resemblance;
  const double r_cup = estimate_resemblance(fb, fingerprint_surface(cup, p)).resemblance;
  RecordProperty("bunny_vs_half", std::to_string(r_half));
  RecordProperty("bunny_vs_teddy", std::to_string(r_teddy));
  RecordProperty("bunny_vs_cup", std::to_string(r_cup));
  EXPECT_GT(r_half, 2.0 * std::max(r_teddy, r_cup));
  EXPECT_GT(r_half, 0.3);  // 0.408 measured; the sampling error at m = 1000 is about 0.016
  EXPECT_LE(r_teddy, 0.05);
  EXPECT_LE(r_cup, 0.05);
}

TEST(ResemblanceReal, EstimateAgreesWithExactWithinChernoffBound) {
  // Pairs that share much, some or little geometry: remeshed, partial scan, articulated poses,
  // unrelated. Each pair's fingerprints use parameters shared by the pair.
  const double eta = 1e-3;  // per pair
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"bunny/reconstruction/bun_zipper.ply", "bunny/reconstruction/bun_zipper_res2.ply"},
      {"bunny/reconstruction/bun_zipper.ply", "bunny/scans/bun000.ply"},
      {"articulated/sumner_horse/horse_ref.obj", "articulated/sumner_horse/horse-01.obj"},
      {"articulated/tosca/cat0.off", "articulated/tosca/cat1.off"},
      {"articulated/tosca/wolf0.off", "articulated/tosca/wolf2.off"},
      {"retrieval/shrec07_watertight/cup_033.off", "retrieval/shrec07_watertight/cup_034.off"},
  };
  for (const auto& [first, second] : pairs) {
    SHAPEPRINT_REQUIRE_DATA(path_a, first);
    SHAPEPRINT_REQUIRE_DATA(path_b, second);
    Surface a = read_surface(path_a), b = read_surface(path_b);
    const FingerprintParams p = defaults_for({&a, &b});
    ShapeSignatures sa = compute_signatures(a, p), sb = compute_signatures(b, p);
    const double exact = exact_resemblance(sa.signatures, sb.signatures);
    const double est =
        estimate_resemblance(make_fingerprint(sa, p, "a"), make_fingerprint(sb, p, "b"))
            .resemblance;
    RecordProperty(shape_name(first) + "_vs_" + shape_name(second),
                   std::to_string(est) + " (exact " + std::to_string(exact) + ")");
    EXPECT_NEAR(est, exact, chernoff_allowance(exact, p.m, eta)) << first << " vs " << second;
    EXPECT_NEAR(est, exact, 0.05) << first << " vs " << second;  // docs/accuracy.md's promise
  }
}

TEST(ResemblanceReal, ComplementFingerprintMatchesTheOtherSideOfASurface) {
  // The mating face of a fragment is the same surface with the normals reversed. Its complement
  // fingerprint (normals flipped before the spin images) must resemble the original's ordinary
  // one, and its ordinary fingerprint must not.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res2.ply");
  const Surface bunny = read_surface(path);
  Surface mating = bunny;
  for (auto& t : mating.triangles) std::swap(t[1], t[2]);
  FingerprintParams p = defaults_for({&bunny});
  const Fingerprint original = fingerprint_surface(bunny, p);
  const double plain = estimate_resemblance(original, fingerprint_surface(mating, p)).resemblance;
  FingerprintParams flipped = p;
  flipped.shingles.flip_normals = true;
  const Fingerprint complement = fingerprint_surface(mating, flipped);
  const double matched = estimate_resemblance(original, complement).resemblance;
  RecordProperty("mating_plain", std::to_string(plain));
  RecordProperty("mating_complement", std::to_string(matched));
  EXPECT_GT(matched, 0.3);
  EXPECT_GT(matched, 4 * plain);
}
