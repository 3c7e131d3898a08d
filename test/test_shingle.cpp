#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "shapeprint/geometry/project_to_surface.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/shingles/shingle.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

/// Two parallel unit squares, z = 0 and z = gap, each a grid of triangles; `cloud` turns the
/// vertices into a point cloud instead.
Surface two_sheets(double gap, bool cloud) {
  Surface s;
  s.name = "two sheets";
  const int n = 80;  // spacing 0.0125: cloud links (3 spacings) stay within a sheet
  for (int sheet = 0; sheet < 2; ++sheet) {
    const int base = static_cast<int>(s.vertices.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        s.vertices.emplace_back(double(i) / n, double(j) / n, sheet * gap);
        s.normals.emplace_back(0, 0, 1);
      }
    for (int i = 0; i < n && !cloud; ++i)
      for (int j = 0; j < n; ++j) {
        int a = base + i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
        s.triangles.emplace_back(a, c, b);
        s.triangles.emplace_back(b, c, d);
      }
  }
  if (!cloud) s.normals.clear();
  return s;
}

void expect_single_sheet(const Surface& s) {
  SurfaceMeasureOptions o;
  o.spacing = 0.01;
  SurfaceMeasure measure = build_surface_measure(s, o);
  ShingleExtractor extractor(measure);
  const double rho = 0.2;  // the ball reaches 0.05 across the gap into the other sheet
  SurfacePoint centre = project_to_surface(measure, Eigen::Vector3d(0.5, 0.5, 0.0));
  const std::vector<int> shingle = extractor.extract(centre, rho).points(measure);
  ASSERT_FALSE(shingle.empty());
  double area = 0;
  for (int i : shingle) {
    EXPECT_LT(std::abs(measure.points[i].z()), 1e-9) << "point from the other sheet";
    EXPECT_LE((measure.points[i] - centre.position).norm(), rho + 1e-12);
    area += measure.weights[i];
  }
  // The kept piece is the disc of radius rho on the first sheet.
  const double disc = M_PI * rho * rho;
  EXPECT_NEAR(area, disc, 0.06 * disc);
}

/// The horse's measure at a fine quadrature spacing (0.5 % of its diagonal), and a shingle radius
/// (8 %) at which balls around a leg also hold the neighbouring leg.
struct HorseMeasure {
  double spacing = 0, rho = 0;
  SurfaceMeasure measure;
  explicit HorseMeasure(const std::string& path) {
    const Surface horse = read_surface(path);
    SurfaceMeasureOptions o;
    o.spacing = spacing = 0.005 * bounding_box_diagonal(horse);
    measure = build_surface_measure(horse, o);
    rho = 0.08 * bounding_box_diagonal(horse);
  }
};

}  // namespace

TEST(Shingle, MeshKeepsOnlyTheComponentOfTheCentre) {
  expect_single_sheet(two_sheets(0.05, false));
}

TEST(Shingle, CloudKeepsOnlyTheComponentOfTheCentre) {
  expect_single_sheet(two_sheets(0.05, true));
}

TEST(Shingle, HorseLegsAreSeparatePieces) {
  // On a real mesh: a ball around a point of a leg also contains the neighbouring leg, which is
  // a different piece; the shingle never contains a point whose geodesic distance is large.
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/sumner_horse/horse_ref.obj");
  const HorseMeasure horse(path);
  const SurfaceMeasure& measure = horse.measure;
  ShingleExtractor extractor(measure);
  const double rho = horse.rho;
  std::size_t shingles_with_dropped_parts = 0;
  double nearest_dropped = std::numeric_limits<double>::infinity();
  for (int i = 0; i < measure.num_points(); i += 97) {
    const SurfacePoint centre{measure.points[i], measure.normals[i], i};
    std::size_t ball = 0;
    measure.grid.visit_ball(centre.position, rho, [&](int, double) { ++ball; });
    const std::vector<int> shingle = extractor.extract(centre, rho).points(measure);
    EXPECT_LE(shingle.size(), ball);
    EXPECT_NE(std::find(shingle.begin(), shingle.end(), i), shingle.end()) << "centre " << i;
    // What is dropped is another piece, not a thinning of this one: no dropped point of the ball
    // lies next to a kept one.
    std::vector<bool> kept(measure.num_points(), false);
    for (int k : shingle) kept[k] = true;
    double closest = std::numeric_limits<double>::infinity();
    measure.grid.visit_ball(centre.position, rho, [&](int d, double) {
      if (kept[d]) return;
      for (int k : shingle)
        closest = std::min(closest, (measure.points[d] - measure.points[k]).norm());
    });
    nearest_dropped = std::min(nearest_dropped, closest);
    shingles_with_dropped_parts += shingle.size() < ball;
  }
  RecordProperty("nearest_dropped_in_spacings", std::to_string(nearest_dropped / horse.spacing));
  EXPECT_GT(nearest_dropped, 2 * horse.spacing);  // 10.4 spacings measured
  EXPECT_GT(shingles_with_dropped_parts, 0u);     // legs, ears: some balls hold several pieces
}

TEST(Shingle, ForEachPointVisitsTheRunsPointsWithinTheRadiusInRunOrder) {
  // Against a plain walk over the same runs, at the shingle's radius and at radii that cut most
  // runs (patches hold more points than the chunks the walk lists them in).
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/sumner_horse/horse_ref.obj");
  const HorseMeasure horse(path);
  const SurfaceMeasure& measure = horse.measure;
  ShingleExtractor extractor(measure);
  const double rho = horse.rho;
  std::size_t runs_longer_than_a_chunk = 0;
  for (int i = 0; i < measure.num_points(); i += 211) {
    const Shingle& shingle =
        extractor.extract(SurfacePoint{measure.points[i], measure.normals[i], i}, rho);
    for (double radius : {rho, rho / 4, rho / 2.7, 2 * rho}) {
      std::vector<int> expected, seen;
      const double r = std::min(radius, rho);
      for (const Shingle::Run& run : shingle.runs) {
        runs_longer_than_a_chunk += run.last - run.first > 32;
        for (int k = run.first; k < run.last; ++k)
          if ((measure.points[k] - shingle.centre).squaredNorm() <= r * r) expected.push_back(k);
      }
      shingle.for_each_point(measure, radius, [&](int k) { seen.push_back(k); });
      EXPECT_EQ(seen, expected) << "centre " << i << " radius " << radius;
    }
  }
  EXPECT_GT(runs_longer_than_a_chunk, 0u);
}
