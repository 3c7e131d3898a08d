// Mesh authentication with the fragile preset (paper, Section 5): rigid motion and reordering
// keep the resemblance, noise destroys it, and a local edit is localised.
#include <gtest/gtest.h>

#include "shapeprint/applications/authenticate.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

FingerprintParams fragile_for(const Surface& s) {
  ParameterRequest r;
  make_fragile(r);
  return resolve_parameters(r, bounding_box_diagonal(s));
}

}  // namespace

TEST(Authenticate, RigidMotionAndReorderingKeepFragileResemblance) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res2.ply");
  const Surface mesh = read_surface(path);
  const Fingerprint original = fingerprint_surface(mesh, fragile_for(mesh));
  const Surface copy =
      fixtures::shuffled(transformed(mesh, fixtures::random_rigid_motion(21, 0.4).matrix()), 22);
  const Authentication a = authenticate(original, copy);
  RecordProperty("resemblance", std::to_string(a.resemblance.resemblance));
  EXPECT_GE(a.resemblance.resemblance, 0.95);
}

TEST(Authenticate, AMovedCopySavedAtFilePrecisionKeepsFragileResemblance) {
  // A copy moved by a motion as large as the shape and written as text with 7 significant
  // digits or as float32: every coordinate is rounded a little differently. With repulsion,
  // which spreads each changed sample over its neighbours, a 7-digit copy of this mesh kept 0.48
  // of the fragile fingerprint (docs/accuracy.md).
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res2.ply");
  const Surface mesh = read_surface(path);
  const Fingerprint original = fingerprint_surface(mesh, fragile_for(mesh));
  const Surface moved = fixtures::shuffled(
      transformed(mesh, fixtures::random_rigid_motion(23, bounding_box_diagonal(mesh)).matrix()),
      24);
  for (fixtures::SavedPrecision p :
       {fixtures::SavedPrecision::Digits7, fixtures::SavedPrecision::Float32}) {
    const Authentication a = authenticate(original, fixtures::resaved(moved, p));
    RecordProperty("resemblance_" + fixtures::to_string(p),
                   std::to_string(a.resemblance.resemblance));
    EXPECT_GE(a.resemblance.resemblance, 0.9) << fixtures::to_string(p);
    EXPECT_LT(region_shares(a.vertex_status).changed, 0.05) << fixtures::to_string(p);
  }
}

TEST(Authenticate, AnOriginalNotMadeForAuthenticationIsRefused) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res3.ply");
  const Surface mesh = read_surface(path);
  const Fingerprint whole_shape =
      fingerprint_surface(mesh, resolve_parameters({}, bounding_box_diagonal(mesh)));
  EXPECT_THROW(authenticate(whole_shape, mesh), IncompatibleError);
  EXPECT_FALSE(made_for_authentication(whole_shape.params));
  EXPECT_TRUE(made_for_authentication(fragile_for(mesh)));
}

TEST(Authenticate, OnePercentNoiseDestroysFragileResemblance) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res2.ply");
  const Surface mesh = read_surface(path);
  const Fingerprint original = fingerprint_surface(mesh, fragile_for(mesh));
  const Surface noisy = fixtures::with_noise(mesh, 0.01 * bounding_box_diagonal(mesh), 5);
  const Authentication a = authenticate(original, noisy);
  RecordProperty("resemblance", std::to_string(a.resemblance.resemblance));
  EXPECT_LT(a.resemblance.resemblance, 0.05);
}

TEST(Authenticate, LocalEditIsLocalised) {
  // A bump over 10 % of the area: most of its vertices must be flagged changed (or uncovered),
  // most of the others reported unchanged. This needs sampling seeded by local geometry only.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res2.ply");
  const Surface mesh = read_surface(path);
  const double diagonal = bounding_box_diagonal(mesh);
  const Fingerprint original = fingerprint_surface(mesh, fragile_for(mesh));
  std::vector<bool> moved;
  const Surface edited = fixtures::displaced_region(mesh, 1000, 0.10, 0.02 * diagonal, &moved);
  const Authentication a = authenticate(original, edited);
  std::size_t moved_count = 0, moved_flagged = 0, kept_count = 0, kept_unchanged = 0;
  for (std::size_t v = 0; v < moved.size(); ++v) {
    const bool unchanged = a.vertex_status[v] == RegionStatus::Unchanged;
    if (moved[v])
      ++moved_count, moved_flagged += !unchanged;
    else
      ++kept_count, kept_unchanged += unchanged;
  }
  RecordProperty("resemblance", std::to_string(a.resemblance.resemblance));
  RecordProperty("edited_vertices_not_unchanged",
                 std::to_string(static_cast<double>(moved_flagged) / moved_count));
  RecordProperty("untouched_vertices_unchanged",
                 std::to_string(static_cast<double>(kept_unchanged) / kept_count));
  // Measured 0.83 and 0.96; a detector that flags everything (or nothing) fails one of them.
  EXPECT_GT(static_cast<double>(moved_flagged) / moved_count, 0.7);
  EXPECT_GT(static_cast<double>(kept_unchanged) / kept_count, 0.9);
  EXPECT_LT(a.resemblance.resemblance, 0.95);
}
