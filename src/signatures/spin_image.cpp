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
/// between points), then added to the bins one point after the other, so every bin's sum is
/// formed in the same order, and rounds the same way, as in a plain loop over the points.
///
/// The four bins of a point are its corner bin (a0, b0) and the ones after it in alpha and beta.
/// Neighbouring points mostly share them, so the four sums stay in registers while the corner
/// stays the same: through memory, every addition would wait for the store of the one before.
/// The bins are laid out with a spare column and a spare row, so that the four are distinct for
/// every corner: where a0 or b0 is the last bin, the shares past it are exactly zero (the
/// fraction towards the next bin is 0) and go to a spare bin, where clamped indices would have
/// added them, as +0, to the corner itself. So the bins come out bit for bit the same.
class SpinImageBinning {
 public:
  /// `bins` holds (alpha_bins + 1) rows of (beta_bins + 1), zeroed: the image and the spares.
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
    return total_;
  }

 private:
  void flush() {
    if (chunk_.size == 0) return;
    shares();
    const int row = nb_ + 1;  // with the spare column
    int current = corner_[0];
    double* b = bins_ + current;
    double r0 = b[0], r1 = b[1], r2 = b[row], r3 = b[row + 1];
    double total = total_;
    for (int k = 0; k < chunk_.size; ++k) {
      if (corner_[k] != current) {
        b[0] = r0, b[1] = r1, b[row] = r2, b[row + 1] = r3;
        current = corner_[k];
        b = bins_ + current;
        r0 = b[0], r1 = b[1], r2 = b[row], r3 = b[row + 1];
      }
      r0 += share_[0][k];
      r1 += share_[1][k];
      r2 += share_[2][k];
      r3 += share_[3][k];
      total += weight_[k];
    }
    b[0] = r0, b[1] = r1, b[row] = r2, b[row + 1] = r3;
    total_ = total;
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
      const float beta = kHeight ? along * inverse_rho : along / std::sqrt(r2);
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
  double total_ = 0.0;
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
  std::vector<double> padded(static_cast<std::size_t>(na + 1) * (nb + 1), 0.0);
  SpinImageBinning binning(padded.data(), shingle.centre, normal, shingle.rho, options);
  shingle.for_each_point(measure, shingle.rho,
                         [&](int i) { binning.add(measure.points[i], measure.weights[i]); });
  const double total = binning.finish();
  std::vector<double> image(static_cast<std::size_t>(na) * nb);
  for (int a = 0; a < na; ++a)
    std::copy_n(padded.begin() + a * (nb + 1), nb, image.begin() + a * nb);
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
