#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/io/read_surface.h"
#include "spin_image_patch.h"
#include "test_support.h"

using namespace shapeprint;
using fixtures::l1;
using fixtures::patch_at;

TEST(SurfaceMeasure, FinerTessellationOfTheSameSurfaceGivesTheSameQuadrature) {
  // Two rounds of midpoint subdivision (16x the triangles, the same surface): at the default
  // spacing the measure keeps about the same points, area and spin images, so the later stages
  // cost the same (measured: 10356 and 11923 points; a finer mesh splits a few more cells into
  // separate pieces).
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  const Surface bunny = read_surface(path);
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = bunny.vertices;
  mesh.triangles_ = bunny.triangles;
  const auto subdivided = mesh.SubdivideMidpoint(2);
  Surface fine;
  fine.vertices = subdivided->vertices_;
  fine.triangles = subdivided->triangles_;
  ASSERT_EQ(fine.triangles.size(), 16 * bunny.triangles.size());
  const double diag = bounding_box_diagonal(bunny), rho = 0.25 * diag;
  SurfaceMeasureOptions o;
  o.spacing = rho / 25;
  const SurfaceMeasure a = build_surface_measure(bunny, o), b = build_surface_measure(fine, o);
  EXPECT_NEAR(b.area, a.area, 1e-9 * a.area);
  EXPECT_NEAR(static_cast<double>(b.num_points()), a.num_points(), 0.2 * a.num_points());
  SpinImageOptions spin;
  double difference = 0;
  const int trials = 4;
  for (int k = 0; k < trials; ++k) {
    const Eigen::Vector3d p = bunny.vertices[(k * 2903) % bunny.vertices.size()];
    difference += l1(patch_at(a, p, rho, spin).image, patch_at(b, p, rho, spin).image) / trials;
  }
  EXPECT_LT(difference, 0.05);
}

TEST(SurfaceMeasure, KeysOfACopyMovedAndResavedAtSixDigitsStayTheSame) {
  // A box of large triangles, as CAD models are: each face is split into a lattice of equal
  // points, so many bulges tie exactly and only a margin keeps rounding from choosing the
  // anchors (with a margin of 1e-9 R, 58 % of the keys of libcgal-demo's joint.off survived such
  // a copy; docs/accuracy.md). The copy is mapped back exactly, so points can be matched by
  // position.
  open3d::geometry::TriangleMesh box = *open3d::geometry::TriangleMesh::CreateBox(2.0, 1.0, 0.5);
  Surface mesh;
  mesh.vertices = box.vertices_;
  mesh.triangles = box.triangles_;
  SurfaceMeasureOptions o;
  o.spacing = 0.01 * bounding_box_diagonal(mesh);
  const SurfaceMeasure original = build_surface_measure(mesh, o);
  for (std::uint64_t seed : {3, 4}) {
    const Eigen::Isometry3d motion =
        fixtures::random_rigid_motion(seed, bounding_box_diagonal(mesh));
    const Surface copy =
        transformed(fixtures::resaved(fixtures::shuffled(transformed(mesh, motion.matrix()), seed),
                                      fixtures::SavedPrecision::Digits6),
                    motion.inverse().matrix());
    const SurfaceMeasure back = build_surface_measure(copy, o);
    ASSERT_EQ(back.num_points(), original.num_points());
    std::size_t matched = 0, same_key = 0, same_tangent = 0;
    for (int i = 0; i < original.num_points(); ++i) {
      int nearest = -1;
      double best = 1e-3 * o.spacing * 1e-3 * o.spacing;
      back.grid.visit_ball(original.points[i], 1e-3 * o.spacing, [&](int j, double d2) {
        if (d2 <= best) best = d2, nearest = j;
      });
      if (nearest < 0) continue;
      ++matched;
      same_key += back.keys[nearest] == original.keys[i];
      same_tangent += back.tangents[nearest].dot(original.tangents[i]) > 0.9999;
    }
    EXPECT_EQ(matched, static_cast<std::size_t>(original.num_points()));
    EXPECT_GT(static_cast<double>(same_key) / matched, 0.99) << "motion " << seed;
    EXPECT_GT(static_cast<double>(same_tangent) / matched, 0.99) << "motion " << seed;
  }
}
