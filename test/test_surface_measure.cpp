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
