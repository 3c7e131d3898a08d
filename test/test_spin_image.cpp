#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "shapeprint/geometry/project_to_surface.h"
#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/shingles/shingle.h"
#include "shapeprint/signatures/spin_image.h"
#include "spin_image_patch.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

SurfaceMeasure measure_of(const Surface& s, double spacing) {
  SurfaceMeasureOptions o;
  o.spacing = spacing;
  return build_surface_measure(s, o);
}

}  // namespace

using fixtures::l1;
using fixtures::Patch;
using fixtures::patch_at;

TEST(SpinImage, FlatDiscPutsAllMassAtBetaZeroGrowingWithAlpha) {
  Surface plane;
  const int n = 30;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) plane.vertices.emplace_back(double(i) / n, double(j) / n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      int a = i * (n + 1) + j;
      plane.triangles.emplace_back(a, a + n + 1, a + 1);
      plane.triangles.emplace_back(a + 1, a + n + 1, a + n + 2);
    }
  SpinImageOptions o;
  o.alpha_bins = 4;
  o.beta_bins = 4;  // beta = 0 lies between the centres of bins 1 and 2
  Patch p = patch_at(measure_of(plane, 0.005), Eigen::Vector3d(0.5, 0.5, 0), 0.3, o);
  EXPECT_NEAR(std::accumulate(p.image.begin(), p.image.end(), 0.0), 1.0, 1e-9);
  double previous = 0;
  for (int a = 0; a < 4; ++a) {
    EXPECT_NEAR(p.image[a * 4 + 0] + p.image[a * 4 + 3], 0.0, 1e-12) << "alpha bin " << a;
    EXPECT_NEAR(p.image[a * 4 + 1], p.image[a * 4 + 2], 1e-9) << "alpha bin " << a;
    const double ring = p.image[a * 4 + 1] + p.image[a * 4 + 2];
    EXPECT_GT(ring, previous) << "area grows with alpha";
    previous = ring;
  }
  // Interpolation keeps the mean alpha of a uniform disc, 2/3 rho, away from the clamped ends.
  double mean_bin = 0;
  for (int a = 0; a < 4; ++a) mean_bin += (a + 0.5) / 4 * (p.image[a * 4 + 1] + p.image[a * 4 + 2]);
  EXPECT_NEAR(mean_bin, 2.0 / 3.0, 0.03);
}

TEST(SpinImage, HeightBetaIsTheSignedHeightOverRho) {
  // On a unit sphere seen from its north pole, a point at chord distance |y| lies |y|^2 / 2 below
  // the tangent plane: the angle beta is -|y| / 2, the height beta -|y|^2 / (2 rho); their
  // area-weighted means over the cap differ by rho / 12.
  const auto sphere = open3d::geometry::TriangleMesh::CreateSphere(1.0, 120);
  Surface s;
  s.vertices = sphere->vertices_;
  s.triangles = sphere->triangles_;
  SpinImageOptions angle;
  angle.alpha_bins = 1;
  angle.beta_bins = 8;  // bins a quarter wide: [-1, -0.75), ..., [0.75, 1]
  SpinImageOptions height = angle;
  height.beta = SpinBeta::Height;
  const double rho = 0.8;
  const SurfaceMeasure measure = measure_of(s, 0.01);
  const Patch a = patch_at(measure, Eigen::Vector3d(0, 0, 1), rho, angle);
  const Patch h = patch_at(measure, Eigen::Vector3d(0, 0, 1), rho, height);
  // Mean beta, from the bilinear bins: bin b's centre is -1 + (b + 0.5) / 4.
  auto mean_beta = [](const std::vector<double>& image) {
    double m = 0;
    for (int b = 0; b < 8; ++b) m += image[b] * (-1 + (b + 0.5) / 4);
    return m;
  };
  // Area-weighted over the cap of chord radius rho: E[|y|] = 2 rho / 3, E[|y|^2] = rho^2 / 2.
  EXPECT_NEAR(mean_beta(a.image), -rho / 3, 0.03);
  EXPECT_NEAR(mean_beta(h.image), -rho / 4, 0.03);
}

TEST(SpinImage, InvariantUnderRigidMotionAndReordering) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  Surface bunny = read_surface(path);
  const double diag = bounding_box_diagonal(bunny);
  const Eigen::Isometry3d motion = fixtures::random_rigid_motion(21, 2.0);
  Surface moved = fixtures::shuffled(transformed(bunny, motion.matrix()), 22);
  SpinImageOptions o;
  const SurfaceMeasure original = measure_of(bunny, 0.002 * diag);
  const SurfaceMeasure posed = measure_of(moved, 0.002 * diag);
  for (const Eigen::Vector3d& where : {bunny.vertices[100], bunny.vertices[20000]}) {
    Patch a = patch_at(original, where, 0.06 * diag, o);
    Patch b = patch_at(posed, motion * where, 0.06 * diag, o);
    EXPECT_LT(l1(a.image, b.image), 1e-6);
    EXPECT_EQ(a.signature, b.signature);
  }
}

namespace {

/// Johnson's bilinear binning written out one point after the other, in the arithmetic type T:
/// float is what spin_image() computes (algorithm 3), double what it computed before. The i-th
/// point visited is added to copy i % copies of the image, and the copies are summed in order.
template <class T>
std::vector<double> plain_spin_image(const SurfaceMeasure& measure, const Shingle& shingle,
                                     const Eigen::Vector3d& n, const SpinImageOptions& o,
                                     int copies) {
  const int na = o.alpha_bins, nb = o.beta_bins;
  const T nx = n.x(), ny = n.y(), nz = n.z(), fna = na, fnb = nb;
  const T alpha_scale = na / shingle.rho, inverse_rho = 1.0 / shingle.rho;
  std::vector<std::vector<double>> image(copies, std::vector<double>(na * nb, 0.0));
  std::vector<double> totals(copies, 0.0);
  int visited = 0;
  for (int i : shingle.points(measure)) {
    const int c = visited++ % copies;
    const Eigen::Vector3d d = measure.points[i] - shingle.centre;
    const T yx = d.x(), yy = d.y(), yz = d.z();
    const T r2 = yx * yx + yy * yy + yz * yz;
    if (!(r2 > 0)) continue;
    const T along = nx * yx + ny * yy + nz * yz;
    const T alpha = std::sqrt(std::max(T(0), r2 - along * along));
    const T b = o.beta == SpinBeta::Angle ? along / std::sqrt(r2) : along * inverse_rho;
    const T fa = std::clamp(alpha * alpha_scale - T(0.5), T(0), fna - 1);
    const T fb = std::clamp((b + 1) * T(0.5) * fnb - T(0.5), T(0), fnb - 1);
    const int a0 = std::min(static_cast<int>(fa), na - 1);
    const int b0 = std::min(static_cast<int>(fb), nb - 1);
    const int a1 = std::min(a0 + 1, na - 1), b1 = std::min(b0 + 1, nb - 1);
    const T ta = fa - a0, tb = fb - b0, w = static_cast<T>(measure.weights[i]);
    image[c][a0 * nb + b0] += w * (1 - ta) * (1 - tb);
    image[c][a0 * nb + b1] += w * (1 - ta) * tb;
    image[c][a1 * nb + b0] += w * ta * (1 - tb);
    image[c][a1 * nb + b1] += w * ta * tb;
    totals[c] += w;
  }
  std::vector<double> sum(na * nb, 0.0);
  double total = 0;
  for (int c = 0; c < copies; ++c) {
    for (int k = 0; k < na * nb; ++k) sum[k] += image[c][k];
    total += totals[c];
  }
  for (double& v : sum) v /= total;
  return sum;
}

/// The zippered bunny and its measure at a quadrature spacing of 0.4 % of its diagonal.
struct BunnyMeasure {
  explicit BunnyMeasure(const std::string& path)
      : bunny(read_surface(path)),
        diag(bounding_box_diagonal(bunny)),
        measure(measure_of(bunny, 0.004 * diag)) {}
  Surface bunny;
  double diag;
  SurfaceMeasure measure;
};

}  // namespace

TEST(SpinImage, EqualsThePlainLoopOverThePointsBitForBit) {
  // The binning is computed in vectorised chunks into four copies of the image; every bin must
  // still be the same sums, added in the same order, as one point after the other into the copy
  // its place picks, whatever instructions the processor has, so a fingerprint never depends on
  // the machine. And single precision moves a bin by less than 1e-7 of
  // the shingle's mass from the exact (double) image, far below the default quantisation step
  // of 1/24 of it.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  const BunnyMeasure b(path);
  ShingleExtractor extractor(b.measure);
  // Images of one row or one column too: the last bins' neighbours are where the binning sends
  // the shares past them.
  const std::pair<int, int> shapes[] = {{5, 7}, {1, 6}, {4, 1}, {1, 1}};
  double worst_against_double = 0;
  for (const SpinBeta beta : {SpinBeta::Angle, SpinBeta::Height})
    for (const auto& [alpha_bins, beta_bins] : shapes) {
      SpinImageOptions o;
      o.beta = beta;
      o.alpha_bins = alpha_bins;
      o.beta_bins = beta_bins;
      for (int v = 0; v < static_cast<int>(b.bunny.vertices.size()); v += 997) {
        const SurfacePoint c = project_to_surface(b.measure, b.bunny.vertices[v]);
        const double rho = 0.1 * b.diag;
        const Shingle& shingle = extractor.extract(c, rho);
        const Eigen::Vector3d n = shingle_normal(b.measure, shingle, rho / 4, c.normal);
        const std::vector<double> expected = plain_spin_image<float>(b.measure, shingle, n, o, 4);
        const std::vector<double> exact = plain_spin_image<double>(b.measure, shingle, n, o, 1);
        const std::vector<double> image = spin_image(b.measure, shingle, n, o);
        ASSERT_EQ(image.size(), expected.size());
        for (std::size_t k = 0; k < image.size(); ++k) {
          EXPECT_EQ(image[k], expected[k])
              << "vertex " << v << ", bin " << k << " of " << alpha_bins << " x " << beta_bins;
          worst_against_double = std::max(worst_against_double, std::abs(image[k] - exact[k]));
        }
      }
    }
  EXPECT_LT(worst_against_double, 1e-6);
  EXPECT_GT(worst_against_double, 0.0);  // the reference in double is a different computation
}

TEST(SpinImage, AQuadraturePointAtTheCentreAddsNothing) {
  // A shingle centred exactly on a quadrature point: that point has no direction (0/0 for the
  // angle) and must add nothing, not even a NaN, for either beta.
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper.ply");
  const BunnyMeasure b(path);
  ShingleExtractor extractor(b.measure);
  for (const SpinBeta beta : {SpinBeta::Angle, SpinBeta::Height}) {
    SpinImageOptions o;
    o.beta = beta;
    for (int j = 0; j < b.measure.num_points(); j += 1999) {
      const SurfacePoint c{b.measure.points[j], b.measure.normals[j], j};
      const Shingle& shingle = extractor.extract(c, 0.1 * b.diag);
      const Eigen::Vector3d n = shingle_normal(b.measure, shingle, 0.025 * b.diag, c.normal);
      const std::vector<double> image = spin_image(b.measure, shingle, n, o);
      const std::vector<double> expected = plain_spin_image<float>(b.measure, shingle, n, o, 4);
      double sum = 0;
      for (std::size_t k = 0; k < image.size(); ++k) {
        ASSERT_TRUE(std::isfinite(image[k])) << "point " << j << ", bin " << k;
        EXPECT_EQ(image[k], expected[k]) << "point " << j << ", bin " << k;
        sum += image[k];
      }
      // The four shares of a point are float products: they sum to its weight within ~1e-7.
      EXPECT_NEAR(sum, 1.0, 1e-6) << "point " << j;
    }
  }
}

TEST(SpinImage, IndependentOfTriangulation) {
  // The same surface meshed differently (the zippered bunny and its decimation) gives nearly
  // the same spin image at the same point; different points give clearly different ones.
  SHAPEPRINT_REQUIRE_DATA(fine_path, "bunny/reconstruction/bun_zipper.ply");
  SHAPEPRINT_REQUIRE_DATA(coarse_path, "bunny/reconstruction/bun_zipper_res2.ply");
  Surface fine = read_surface(fine_path), coarse = read_surface(coarse_path);
  const double diag = bounding_box_diagonal(fine);
  SpinImageOptions o;
  double same = 0, different = 0;
  const int trials = 12;
  const SurfaceMeasure fine_measure = measure_of(fine, 0.002 * diag);
  const SurfaceMeasure coarse_measure = measure_of(coarse, 0.002 * diag);
  for (int k = 0; k < trials; ++k) {
    const Eigen::Vector3d p = fine.vertices[(k * 2903) % fine.vertices.size()];
    const Eigen::Vector3d q = fine.vertices[(k * 2903 + 15000) % fine.vertices.size()];
    Patch a = patch_at(fine_measure, p, 0.06 * diag, o);
    Patch b = patch_at(coarse_measure, p, 0.06 * diag, o);
    Patch c = patch_at(fine_measure, q, 0.06 * diag, o);
    same += l1(a.image, b.image) / trials;
    different += l1(a.image, c.image) / trials;
  }
  EXPECT_LT(same, 0.15);
  EXPECT_GT(different, 3 * same);
}

TEST(SpinImage, QuantisationPacksBitsPerBin) {
  SpinImageOptions o;
  o.alpha_bins = 2;
  o.beta_bins = 2;
  o.bits_per_bin = 2;
  o.bin_step = 1.0;  // level = floor(v * 4), capped at 3
  auto packed = quantise_spin_image({0.1, 0.3, 0.6, 0.0}, o);
  ASSERT_EQ(packed.size(), 1u);
  // levels 0, 1, 2, 0 -> bits 00 10 01 00 (little-endian within the byte)
  EXPECT_EQ(packed[0], 0b00100100);
}
