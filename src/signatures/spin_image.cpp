#include "shapeprint/signatures/spin_image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shapeprint {

namespace {

constexpr int kChunk = 64;

/// A chunk of shingle points in structure-of-arrays form, so the per-point arithmetic of the
/// spin image runs as vector instructions. Single precision, so an instruction handles eight
/// points instead of four: the offsets from the centre are taken in double first, so they keep
/// a precision relative to rho, and a bin moves by about 1e-7 of the shingle's mass, far below
/// the quantisation step (algorithm 3; docs/performance.md).
struct PointChunk {
  float x[kChunk], y[kChunk], z[kChunk], w[kChunk];
  int size = 0;
};

/// Bilinear (soft) binning, as in Johnson's spin images: a point's weight is shared between the
/// four nearest bin centres, so bin values change smoothly as the centre or the sampling moves,
/// and codes flip less. The shares of a chunk are computed first (vectorised: no dependence
/// between points), then added to the bins.
///
/// The four bins of a point are its corner bin (a0, b0) and the ones after it in alpha and beta,
/// and neighbouring points mostly share them: added to one image, each addition would wait for
/// the one before. So consecutive points go to kCopies copies of the image in turn, and the
/// copies are summed at the end. Every bin is then a fixed sequence of additions, the same on
/// every machine, with no branch on the data. The copies have a spare column and a spare row for
/// the shares past the last bins, which are exactly zero, so no index needs clamping.
class SpinImageBinning {
 public:
  static constexpr int kCopies = 4;

  /// The layout of `bins`: kCopies copies of (alpha_bins + 1) rows of (beta_bins + 1).
  static std::size_t copy_size(const SpinImageOptions& o) {
    return static_cast<std::size_t>(o.alpha_bins + 1) * (o.beta_bins + 1);
  }

  /// `bins` holds kCopies * copy_size(options) zeros.
  SpinImageBinning(double* bins, const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                   double rho, const SpinImageOptions& options)
      : bins_(bins),
        centre_(centre),
        normal_(normal),
        rho_(rho),
        height_(options.beta == SpinBeta::Height),
        na_(options.alpha_bins),
        nb_(options.beta_bins) {}

  void add(const Eigen::Vector3d& p, double weight) {
    chunk_.x[chunk_.size] = static_cast<float>(p.x() - centre_.x());
    chunk_.y[chunk_.size] = static_cast<float>(p.y() - centre_.y());
    chunk_.z[chunk_.size] = static_cast<float>(p.z() - centre_.z());
    chunk_.w[chunk_.size] = static_cast<float>(weight);
    if (++chunk_.size == kChunk) flush();
  }

  /// Bins what is left in the chunk; returns the total weight binned.
  double finish() {
    flush();
    double total = 0;
    for (double t : totals_) total += t;
    return total;
  }

 private:
  // kChunk is a multiple of kCopies, so point k of a chunk goes to the copy its place in the
  // whole sequence picks.
  static_assert(kChunk % kCopies == 0);

  void flush() {
    if (chunk_.size == 0) return;
    shares();
    const int row = nb_ + 1, copy = (na_ + 1) * row;  // with the spare column and row
    for (int k = 0; k < chunk_.size; ++k) {
      double* b = bins_ + (k % kCopies) * copy + corner_[k];
      b[0] += share_[0][k];
      b[1] += share_[1][k];
      b[row] += share_[2][k];
      b[row + 1] += share_[3][k];
      totals_[k % kCopies] += weight_[k];
    }
    chunk_.size = 0;
  }

  // AVX2 where the processor has it, without FMA: a fused multiply-add would round differently
  // from the baseline build, and fingerprints must not depend on the machine. For the same
  // reason the divisions and square roots are the exact ones, not the approximate reciprocals.
  __attribute__((target_clones("avx2", "default"))) void shares() {
    if (height_)
      shares_with<true>();
    else
      shares_with<false>();
  }

  template <bool kHeight>
  [[gnu::always_inline]] void shares_with() {
    const int n = chunk_.size;
    const float nx = normal_.x(), ny = normal_.y(), nz = normal_.z();
    const float na = na_, nb = nb_;
    const float alpha_scale = na_ / rho_, inverse_rho = 1.0 / rho_;
    const int last_a = na_ - 1, last_b = nb_ - 1, row = nb_ + 1;
    for (int k = 0; k < n; ++k) {
      const float yx = chunk_.x[k], yy = chunk_.y[k], yz = chunk_.z[k];
      const float r2 = yx * yx + yy * yy + yz * yz;
      const float along = nx * yx + ny * yy + nz * yz;
      const float alpha = std::sqrt(std::max(0.0f, r2 - along * along));
      // At the centre itself (r2 = 0) the angle is 0/0: 0 instead, so no NaN reaches the casts.
      const float beta = kHeight ? along * inverse_rho : r2 > 0 ? along / std::sqrt(r2) : 0.0f;
      const float fa = std::min(std::max(alpha * alpha_scale - 0.5f, 0.0f), na - 1.0f);
      const float fb = std::min(std::max((beta + 1.0f) * 0.5f * nb - 0.5f, 0.0f), nb - 1.0f);
      const int a0 = std::min(static_cast<int>(fa), last_a);
      const int b0 = std::min(static_cast<int>(fb), last_b);
      const float ta = fa - a0, tb = fb - b0;
      // A point at the centre has no direction: it adds nothing, not even to the total.
      const bool inside = r2 > 0;
      const float w = inside ? chunk_.w[k] : 0.0f;
      weight_[k] = w;
      corner_[k] = inside ? a0 * row + b0 : 0;
      share_[0][k] = inside ? w * (1 - ta) * (1 - tb) : 0.0f;
      share_[1][k] = inside ? w * (1 - ta) * tb : 0.0f;
      share_[2][k] = inside ? w * ta * (1 - tb) : 0.0f;
      share_[3][k] = inside ? w * ta * tb : 0.0f;
    }
  }

  double* bins_;
  Eigen::Vector3d centre_, normal_;
  double rho_;
  bool height_;
  int na_, nb_;
  double totals_[kCopies] = {};
  PointChunk chunk_;
  int corner_[kChunk];
  float share_[4][kChunk], weight_[kChunk];
};

}  // namespace

std::string to_string(SpinBeta beta) { return beta == SpinBeta::Angle ? "angle" : "height"; }

SpinBeta spin_beta_from_string(const std::string& name) {
  if (name == "angle") return SpinBeta::Angle;
  if (name == "height") return SpinBeta::Height;
  throw std::invalid_argument("unknown spin-image beta '" + name + "' (angle or height)");
}

std::vector<double> spin_image(const SurfaceMeasure& measure, const Shingle& shingle,
                               const Eigen::Vector3d& normal, const SpinImageOptions& options) {
  const int na = options.alpha_bins, nb = options.beta_bins;
  const std::size_t copy = SpinImageBinning::copy_size(options);
  std::vector<double> copies(SpinImageBinning::kCopies * copy, 0.0);
  SpinImageBinning binning(copies.data(), shingle.centre, normal, shingle.rho, options);
  shingle.for_each_point(measure, shingle.rho,
                         [&](int i) { binning.add(measure.points[i], measure.weights[i]); });
  const double total = binning.finish();
  std::vector<double> image(static_cast<std::size_t>(na) * nb, 0.0);
  for (int c = 0; c < SpinImageBinning::kCopies; ++c)
    for (int a = 0; a < na; ++a)
      for (int b = 0; b < nb; ++b) image[a * nb + b] += copies[c * copy + a * (nb + 1) + b];
  if (total > 0)
    for (double& v : image) v /= total;
  return image;
}

Signature quantise_spin_image(const std::vector<double>& image, const SpinImageOptions& options) {
  const int bits = options.bits_per_bin;
  const int max_level = (1 << bits) - 1;
  const double scale = static_cast<double>(image.size()) / options.bin_step;
  Signature packed((image.size() * bits + 7) / 8, 0);
  std::size_t bit = 0;
  for (double v : image) {
    int level = std::min(max_level, static_cast<int>(v * scale));
    for (int k = 0; k < bits; ++k, ++bit)
      if (level >> k & 1) packed[bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  return packed;
}

Eigen::Vector3d shingle_normal(const SurfaceMeasure& measure, const Shingle& shingle, double radius,
                               const Eigen::Vector3d& reference) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  shingle.for_each_point(measure, radius,
                         [&](int i) { sum += measure.weights[i] * measure.normals[i]; });
  if (sum.norm() <= 1e-12 * std::max(1.0, measure.area)) return reference;
  sum.normalize();
  return sum.dot(reference) < 0 ? -sum : sum;
}

}  // namespace shapeprint
