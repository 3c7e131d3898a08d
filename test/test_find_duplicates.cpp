// Finding copies, variants and parts: the LSH self-join finds exactly the pairs that share a
// band, the containment estimate is exact on multiset sizes, the motion fit recovers rigid
// motions and reflections from noisy matches, and on a real mesh every kind of copy is found,
// related as it was made, with its transform, and nothing unrelated joins the group; a mesh's
// separate pieces are told apart, a model is found as a piece of a plate of its copies, and a
// model cut down is a part, not a variant.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "scratch.h"
#include "shapeprint/alignment/fit_matched_motion.h"
#include "shapeprint/applications/find_duplicates.h"
#include "shapeprint/geometry/separate_pieces.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/retrieval/lsh_self_join.h"
#include "test_support.h"

using namespace shapeprint;

TEST(LshSelfJoin, FindsExactlyThePairsThatShareABand) {
  std::mt19937_64 rng(3);
  const int m = 200;
  PackedFingerprints packed(m);
  std::vector<std::vector<std::uint64_t>> keys;
  for (int i = 0; i < 300; ++i) {
    // Every fifth row resembles the one before it (0.5-0.9 shared components), the rest are
    // unrelated.
    const bool planted = i % 5 == 1;
    keys.push_back(fixtures::synthetic_keys(rng, m, planted ? &keys.back() : nullptr,
                                            planted ? 0.5 + 0.1 * (i % 4) : 0));
    packed.add(i, keys.back());
  }
  const LshBands bands{50, 4};
  const std::vector<RowPair> found = lsh_candidate_pairs(packed, bands);
  std::set<RowPair> expected;
  for (std::uint32_t i = 0; i < keys.size(); ++i)
    for (std::uint32_t j = i + 1; j < keys.size(); ++j) {
      const std::vector<std::uint64_t> a = band_keys(keys[i], bands), b = band_keys(keys[j], bands);
      for (int k = 0; k < bands.bands; ++k)
        if (a[k] == b[k]) {
          expected.insert({i, j});
          break;
        }
    }
  EXPECT_EQ(std::set<RowPair>(found.begin(), found.end()), expected);
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
  // Planted pairs (resemblance >= 0.5 with r = 4 rows and 50 bands: P >= 0.96) are all found.
  int planted_found = 0;
  for (const RowPair& p : found) planted_found += p.second == p.first + 1 && p.second % 5 == 1;
  EXPECT_EQ(planted_found, 60);
  EXPECT_THROW(lsh_candidate_pairs(packed, LshBands{60, 4}), std::invalid_argument);
}

TEST(Containment, IsExactOnMultisetSizes) {
  // A of 70 inside B of 100: |A n B| = 70, |A u B| = 100.
  EXPECT_NEAR(containment_estimate(0.7, 70, 100), 1.0, 1e-12);
  // Half of A (40 of 80) shared with B of 60: r = 40 / 100.
  EXPECT_NEAR(containment_estimate(0.4, 80, 60), 0.5, 1e-12);
  EXPECT_EQ(containment_estimate(0.0, 10, 10), 0.0);
  EXPECT_LE(containment_estimate(0.99, 100, 10), 1.0);
}

namespace {

/// Matches of random centres on a unit shape carried by `motion`, of which `outliers` share are
/// paired with random points instead.
std::vector<MatchedShingle> noisy_matches(const Eigen::Matrix4d& motion, const Eigen::Matrix3Xd& a,
                                          double outliers, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), jitter(-0.002, 0.002);
  std::vector<MatchedShingle> out;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    MatchedShingle s;
    s.centre_a = a.col(i).cast<float>();
    Eigen::Vector3d b = motion.topLeftCorner<3, 3>() * a.col(i) + motion.topRightCorner<3, 1>();
    if (u(rng) < outliers) b = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2;
    s.centre_b = (b + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng))).cast<float>();
    out.push_back(s);
  }
  return out;
}

Eigen::Matrix4d as_matrix(const Eigen::Isometry3d& t) { return t.matrix(); }

}  // namespace

TEST(FitMatchedMotion, RecoversRigidMotionsAndReflectionsAndLeavesSymmetricShapesUnflagged) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Matrix3Xd a(3, 80);
  for (Eigen::Index i = 0; i < a.cols(); ++i)
    a.col(i) = Eigen::Vector3d(u(rng), 0.6 * u(rng), 0.3 * u(rng));
  const Eigen::Matrix4d motion = as_matrix(fixtures::random_rigid_motion(9, 1.0));
  MotionFitOptions o;
  o.tolerance = 0.02;

  const MatchedMotion rigid = fit_matched_motion(noisy_matches(motion, a, 0.6, 1), o);
  ASSERT_TRUE(rigid.found);
  EXPECT_FALSE(rigid.mirrored);
  EXPECT_LT((rigid.a_to_b - motion).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_GE(rigid.inliers, 20);

  Eigen::Matrix4d reflection = motion;
  reflection.col(0) = -reflection.col(0);  // motion after x -> -x
  const MatchedMotion mirrored = fit_matched_motion(noisy_matches(reflection, a, 0.6, 2), o);
  ASSERT_TRUE(mirrored.found);
  EXPECT_TRUE(mirrored.mirrored);
  EXPECT_LT((mirrored.a_to_b.topLeftCorner<3, 3>().determinant()), 0);
  EXPECT_LT((mirrored.a_to_b - reflection).cwiseAbs().maxCoeff(), 0.02);

  // A shape symmetric under S: x -> 1 - x. Its mirror image is also a rigid motion of it
  // (reflection * S), and shingles that look alike match either way: about half of the matches
  // follow each, and handedness cannot be told.
  Eigen::Matrix4d s = Eigen::Matrix4d::Identity();
  s(0, 0) = -1;
  s(0, 3) = 1;
  const Eigen::Matrix3Xd half_a = a.leftCols(40), half_b = a.rightCols(40);
  std::vector<MatchedShingle> mirror_matches = noisy_matches(reflection, half_a, 0.2, 3);
  for (const MatchedShingle& m : noisy_matches(reflection * s, half_b, 0.2, 4))
    mirror_matches.push_back(m);
  const MatchedMotion ambiguous = fit_matched_motion(mirror_matches, o);
  EXPECT_TRUE(ambiguous.found);
  EXPECT_FALSE(ambiguous.mirrored);
  EXPECT_GE(ambiguous.other_handedness_inliers, ambiguous.inliers / 2);

  // Random pairs fit no motion.
  EXPECT_FALSE(fit_matched_motion(noisy_matches(motion, a, 1.0, 4), o).found);
  o.tolerance = 0;
  EXPECT_THROW(fit_matched_motion(mirror_matches, o), std::invalid_argument);
}

namespace {

/// `a` and `b` in one file: `b` scaled to `scale` times a's diagonal and placed beside it.
Surface merged(const Surface& a, const Surface& b, double scale) {
  Surface out = a;
  const double da = bounding_box_diagonal(a), s = scale * da / bounding_box_diagonal(b);
  const Eigen::Vector3d shift = Eigen::Vector3d(da * (0.6 + 0.5 * scale), 0, 0);
  for (const Eigen::Vector3d& v : b.vertices) out.vertices.push_back(s * v + shift);
  const int offset = static_cast<int>(a.vertices.size());
  for (const Eigen::Vector3i& f : b.triangles)
    out.triangles.push_back(f + Eigen::Vector3i::Constant(offset));
  return out;
}

const DuplicatePair* find_pair(const Duplicates& d, const std::string& a, const std::string& b) {
  for (const DuplicatePair& p : d.pairs)
    if (d.paths[p.a].ends_with(a) && d.paths[p.b].ends_with(b)) return &p;
  return nullptr;
}

}  // namespace

TEST(FindDuplicates, EveryKindOfCopyIsFoundRelatedAndPlacedAndNothingUnrelatedJoins) {
  SHAPEPRINT_REQUIRE_DATA(bunny_path, "bunny/reconstruction/bun_zipper_res2.ply");
  SHAPEPRINT_REQUIRE_DATA(horse_path, "articulated/sumner_horse/horse_ref.obj");
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  const Surface bunny = read_surface(bunny_path), horse = read_surface(horse_path);
  const std::string dir = fixtures::scratch_dir().string();
  const double diagonal = bounding_box_diagonal(bunny);
  const Eigen::Matrix4d motion = as_matrix(fixtures::random_rigid_motion(11, diagonal));
  Eigen::Matrix4d mirror = motion;
  mirror.col(0) = -mirror.col(0);
  Eigen::Matrix4d inches = Eigen::Matrix4d::Identity();
  inches.topLeftCorner<3, 3>() *= 25.4;
  write_surface(bunny, dir + "/bunny.ply");
  write_surface(
      fixtures::resaved(fixtures::mapped(bunny, motion), fixtures::SavedPrecision::Digits7),
      dir + "/bunny_moved.ply");
  write_surface(fixtures::mapped(bunny, inches), dir + "/bunny_inches.ply");
  write_surface(fixtures::mapped(bunny, mirror), dir + "/bunny_mirrored.ply");
  write_surface(fixtures::cropped(bunny, 0.7, Eigen::Vector3d(0, 1, 0)), dir + "/bunny_cut.ply");
  // The horse moved next to the bunny: what matters is that the bunny is a part of the file.
  Surface horse_beside = horse;
  const Eigen::Vector3d centre = 0.5 * (horse.vertices.front() + horse.vertices.back());
  for (Eigen::Vector3d& v : horse_beside.vertices) v -= centre;
  write_surface(merged(bunny, horse_beside, 0.6), dir + "/bunny_and_horse.ply");
  const std::vector<std::string> paths = {dir + "/bunny.ply",
                                          dir + "/bunny_moved.ply",
                                          dir + "/bunny_inches.ply",
                                          dir + "/bunny_mirrored.ply",
                                          dir + "/bunny_cut.ply",
                                          dir + "/bunny_and_horse.ply",
                                          cup_path};
  const Duplicates d = find_duplicates(paths, {});

  // One group: the bunny, its copies and the file it is part of; the cup stays alone.
  ASSERT_EQ(d.groups.size(), 1u);
  EXPECT_EQ(d.groups[0], (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  for (const DuplicatePair& p : d.pairs) EXPECT_NE(p.b, 6u) << d.paths[p.a];

  // A copy keeps its samples, so its matched centres coincide and the transform is close. A
  // mirror image is sampled anew (the samples' polar angles turn the other way), and so is a part
  // (its quadrature grid lies in its own principal-axes frame): their centres and transforms are
  // as good as the sample spacing delta (1 % of the diagonal).
  auto expect_transform = [&](const DuplicatePair* p, const Eigen::Matrix4d& truth,
                              bool resampled = false) {
    ASSERT_TRUE(p && p->transform);
    SCOPED_TRACE(d.paths[p->a] + " onto " + d.paths[p->b]);
    const Eigen::Matrix4d& t = *p->transform;
    const double scale = std::cbrt(std::abs(truth.topLeftCorner<3, 3>().determinant()));
    EXPECT_LT((t.topLeftCorner<3, 3>() - truth.topLeftCorner<3, 3>()).norm() / scale,
              resampled ? 0.1 : 0.002);
    EXPECT_LT((t.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm(),
              (resampled ? 0.02 : 0.001) * diagonal * scale);
  };
  const DuplicatePair* moved = find_pair(d, "/bunny.ply", "/bunny_moved.ply");
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->relation, Relation::Copy);
  EXPECT_FALSE(moved->mirrored);
  expect_transform(moved, motion);
  const DuplicatePair* rescaled = find_pair(d, "/bunny.ply", "/bunny_inches.ply");
  ASSERT_TRUE(rescaled);
  EXPECT_EQ(rescaled->relation, Relation::Copy);
  expect_transform(rescaled, inches);
  const DuplicatePair* mirrored = find_pair(d, "/bunny.ply", "/bunny_mirrored.ply");
  ASSERT_TRUE(mirrored);
  EXPECT_TRUE(mirrored->mirrored);
  expect_transform(mirrored, mirror, true);
  // Parts come first in their pair.
  const DuplicatePair* cut = find_pair(d, "/bunny_cut.ply", "/bunny.ply");
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->relation, Relation::Part);
  ASSERT_TRUE(cut->containment);
  EXPECT_GE(*cut->containment, 0.5);
  expect_transform(cut, Eigen::Matrix4d::Identity(), true);
  const DuplicatePair* in_merged = find_pair(d, "/bunny.ply", "/bunny_and_horse.ply");
  ASSERT_TRUE(in_merged);
  EXPECT_EQ(in_merged->relation, Relation::Part);
  expect_transform(in_merged, Eigen::Matrix4d::Identity(), true);
  for (const DuplicatePair& p : d.pairs) {
    if (!d.paths[p.a].ends_with("mirrored.ply") && !d.paths[p.b].ends_with("mirrored.ply")) {
      EXPECT_FALSE(p.mirrored) << d.paths[p.a] << " " << d.paths[p.b];
    }
  }

  // The same inputs give the same answer.
  EXPECT_EQ(to_json(find_duplicates(paths, {})), to_json(d));
}

TEST(SeparatePieces, TellsApartPiecesOfATenthOfTheAreaLargestFirstAndIgnoresSpecks) {
  SHAPEPRINT_REQUIRE_DATA(bunny_path, "bunny/reconstruction/bun_zipper_res2.ply");
  SHAPEPRINT_REQUIRE_DATA(horse_path, "articulated/sumner_horse/horse_ref.obj");
  const Surface bunny = read_surface(bunny_path), horse = read_surface(horse_path);
  EXPECT_TRUE(separate_pieces(bunny, 0.1, 8).empty());
  Surface both = merged(bunny, horse, 0.6);
  // A speck far away: a piece, but of far less than a tenth of the area.
  const int n = static_cast<int>(both.vertices.size());
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(9, 9, 9), Eigen::Vector3d(9.001, 9, 9), Eigen::Vector3d(9, 9.001, 9)})
    both.vertices.push_back(v);
  both.triangles.push_back({n, n + 1, n + 2});
  both.name = "both";
  const std::vector<Surface> pieces = separate_pieces(both, 0.1, 8);
  ASSERT_EQ(pieces.size(), 2u);
  const double bunny_area = mesh_area(bunny), horse_area = mesh_area(pieces[1]);
  EXPECT_GT(bunny_area, horse_area);  // the horse is scaled to 0.6 of the bunny's diagonal
  EXPECT_NEAR(mesh_area(pieces[0]), bunny_area, 1e-9 * bunny_area);
  EXPECT_EQ(pieces[0].triangles.size(), bunny.triangles.size());
  EXPECT_EQ(pieces[1].triangles.size(), horse.triangles.size());
  EXPECT_EQ(pieces[0].name, "both piece 1");
  EXPECT_NEAR(bounding_box_diagonal(pieces[0]), bounding_box_diagonal(bunny),
              1e-9 * bounding_box_diagonal(bunny));
  EXPECT_EQ(separate_pieces(both, 0.1, 1).size(), 0u);  // one piece allowed: nothing to tell apart
  EXPECT_TRUE(separate_pieces(both, 0.6, 8).empty());   // only the bunny holds 60 %
}

TEST(FindDuplicates, AModelIsFoundAsAPieceOfAPlateOfItsCopiesWithTheMotionOntoThatPiece) {
  SHAPEPRINT_REQUIRE_DATA(bunny_path, "bunny/reconstruction/bun_zipper_res2.ply");
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  const Surface bunny = read_surface(bunny_path);
  const double diagonal = bounding_box_diagonal(bunny);
  // Four copies, each turned its own way, on a 2 x 2 grid: the plate's diagonal is about three
  // times the bunny's, so the two share no part scale and only the pieces can relate them.
  Surface plate;
  std::vector<Eigen::Matrix4d> motions;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix4d motion = as_matrix(fixtures::random_rigid_motion(20 + k, 0));
    motion.topRightCorner<3, 1>() += 1.5 * diagonal * Eigen::Vector3d(k % 2, k / 2, 0);
    motions.push_back(motion);
    const Surface copy = fixtures::mapped(bunny, motion);
    const int offset = static_cast<int>(plate.vertices.size());
    plate.vertices.insert(plate.vertices.end(), copy.vertices.begin(), copy.vertices.end());
    for (const Eigen::Vector3i& f : copy.triangles)
      plate.triangles.push_back(f + Eigen::Vector3i::Constant(offset));
  }
  const std::string dir = fixtures::scratch_dir().string();
  write_surface(bunny, dir + "/bunny.ply");
  write_surface(plate, dir + "/plate.ply");
  const std::vector<std::string> paths = {dir + "/bunny.ply", dir + "/plate.ply", cup_path};

  const Duplicates d = find_duplicates(paths, {});
  ASSERT_EQ(d.pairs.size(), 1u) << to_json(d).dump();
  const DuplicatePair& p = d.pairs[0];
  EXPECT_TRUE(d.paths[p.a].ends_with("/bunny.ply") && d.paths[p.b].ends_with("/plate.ply"));
  EXPECT_EQ(p.relation, Relation::Part);
  ASSERT_GE(p.piece, 1u);
  ASSERT_LE(p.piece, 4u);
  ASSERT_TRUE(p.verified_containment && p.transform);
  EXPECT_GE(*p.verified_containment, 0.8);  // a copy of the piece
  EXPECT_FALSE(p.mirrored);
  // The transform lays the bunny on one of the four copies, as a moved copy's does.
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Matrix4d& motion : motions)
    best = std::min(best, (*p.transform - motion).norm() / diagonal);
  EXPECT_LT(best, 0.002);
  EXPECT_EQ(to_json(find_duplicates(paths, {})), to_json(d));

  DuplicateOptions whole_files;
  whole_files.pieces = false;
  for (const DuplicatePair& q : find_duplicates(paths, whole_files).pairs) EXPECT_EQ(q.piece, 0u);
}

TEST(FindDuplicates, RefusesFingerprintsAndNamesUnreadableInputs) {
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  const std::string dir = fixtures::scratch_dir().string();
  try {
    find_duplicates({cup_path, dir + "/a.fp"}, {});
    FAIL() << "a .fp input was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a.fp"), std::string::npos) << e.what();
  }
  EXPECT_THROW(find_duplicates({cup_path, dir + "/missing.off"}, {}), InputError);
  SkippedInputs skipped;
  const Duplicates d = find_duplicates({cup_path, dir + "/missing.off", cup_path}, {}, &skipped);
  EXPECT_EQ(skipped.size(), 1u);
  ASSERT_EQ(d.paths.size(), 2u);
  ASSERT_EQ(d.pairs.size(), 1u);  // the same file twice is a copy of itself
  EXPECT_EQ(d.pairs[0].relation, Relation::Copy);
  DuplicateOptions bad;
  bad.min_resemblance = 0.9;
  bad.copy_resemblance = 0.5;
  EXPECT_THROW(find_duplicates({cup_path, cup_path}, bad), std::invalid_argument);
  DuplicateOptions bad_ratio;
  bad_ratio.part_size_ratio = 1.5;
  EXPECT_THROW(find_duplicates({cup_path, cup_path}, bad_ratio), std::invalid_argument);
}

TEST(FindDuplicates, AModelCutDownIsAPartEvenWhenItResemblesAsMuchAsAVariant) {
  // Cut to 70 % of its area, this bust still resembles the whole as much as a variant does
  // (verified 0.054), but it holds clearly fewer shingles than the whole at the part scale: it
  // is a part of it. A copy decimated to half keeps as many shingles and stays a variant.
  SHAPEPRINT_REQUIRE_DATA(bust_path, "retrieval/shrec07_watertight/bust_310.off");
  const Surface bust = read_surface(bust_path);
  const std::string dir = fixtures::scratch_dir().string();
  write_surface(fixtures::cropped(bust, 0.7, Eigen::Vector3d(0, 1, 1).normalized()),
                dir + "/bust_cut.ply");
  write_surface(fixtures::decimated(bust, 0.5), dir + "/bust_decimated.ply");
  const Duplicates d =
      find_duplicates({bust_path, dir + "/bust_cut.ply", dir + "/bust_decimated.ply"}, {});
  const DuplicatePair* cut = find_pair(d, "/bust_cut.ply", "/bust_310.off");
  ASSERT_TRUE(cut);
  ASSERT_GE(cut->verified, DuplicateOptions{}.min_resemblance);
  EXPECT_EQ(cut->relation, Relation::Part);
  ASSERT_TRUE(cut->size_ratio);
  EXPECT_NEAR(*cut->size_ratio, 0.7, 0.03);
  const DuplicatePair* decimated = find_pair(d, "/bust_310.off", "/bust_decimated.ply");
  ASSERT_TRUE(decimated);
  EXPECT_EQ(decimated->relation, Relation::Variant);
  ASSERT_TRUE(decimated->size_ratio);
  EXPECT_GT(*decimated->size_ratio, DuplicateOptions{}.part_size_ratio);
  // Without the size rule the cut resembles as a variant.
  DuplicateOptions no_size_rule;
  no_size_rule.part_size_ratio = 0;
  const Duplicates plain = find_duplicates(
      {bust_path, dir + "/bust_cut.ply", dir + "/bust_decimated.ply"}, no_size_rule);
  const DuplicatePair* cut_plain = find_pair(plain, "/bust_310.off", "/bust_cut.ply");
  ASSERT_TRUE(cut_plain);
  EXPECT_EQ(cut_plain->relation, Relation::Variant);
}

TEST(FindDuplicates, ANoisyCopyThatFewShinglesVerifyIsFoundOnItsSurfaceAndAnotherModelIsNot) {
  SHAPEPRINT_REQUIRE_DATA(human_path, "retrieval/shrec07_watertight/human_001.off");
  SHAPEPRINT_REQUIRE_DATA(other_path, "retrieval/shrec07_watertight/human_012.off");
  const Surface human = read_surface(human_path);
  const double diagonal = bounding_box_diagonal(human);
  // 0.5 % of the diagonal of noise, moved: most shingles change, and of the matches that remain
  // too few fit one motion for the verified resemblance to relate the pair.
  const Eigen::Matrix4d motion = as_matrix(fixtures::random_rigid_motion(3, diagonal));
  const Surface noisy = fixtures::with_noise(fixtures::mapped(human, motion), 0.005 * diagonal, 9);
  const std::vector<Surface> surfaces = {human, noisy, read_surface(other_path)};
  const std::vector<std::string> names = {"human", "noisy", "other human"};

  DuplicateOptions without;
  without.surface_check = false;
  const Duplicates plain = find_duplicates(surfaces, names, without);
  EXPECT_EQ(find_pair(plain, "human", "noisy"), nullptr);

  const Duplicates d = find_duplicates(surfaces, names, {});
  const DuplicatePair* found = find_pair(d, "human", "noisy");
  ASSERT_TRUE(found);
  EXPECT_LT(found->verified, DuplicateOptions{}.min_resemblance);
  ASSERT_TRUE(found->surface_share);
  EXPECT_GE(*found->surface_share, DuplicateOptions{}.min_surface_share);
  EXPECT_EQ(found->relation, Relation::Variant);
  // The few fitting matches take the (nearly mirror-symmetric) human onto its copy by a reflection;
  // a rigid motion explains its surface as well, so it is not called mirrored, and the transform
  // is the ICP-refined motion: the true one within the noise.
  EXPECT_FALSE(found->mirrored);
  ASSERT_TRUE(found->transform);
  EXPECT_LT(fixtures::rotation_degrees(motion.topLeftCorner<3, 3>().transpose() *
                                       found->transform->topLeftCorner<3, 3>()),
            1.0);
  EXPECT_LT((found->transform->topRightCorner<3, 1>() - motion.topRightCorner<3, 1>()).norm(),
            0.005 * diagonal);
  // Another human of the same class is not related to either, and the answer repeats.
  for (const DuplicatePair& p : d.pairs) EXPECT_NE(d.paths[p.b], "other human") << d.paths[p.a];
  EXPECT_EQ(to_json(find_duplicates(surfaces, names, {})), to_json(d));
}
