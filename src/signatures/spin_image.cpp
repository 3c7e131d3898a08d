#include "shapeprint/signatures/spin_image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shapeprint {

namespace {

// Bilinear (soft) binning, as in Johnson's spin images: a point's weight is shared between the
// four nearest bin centres, so bin values change smoothly as the centre or the sampling moves,
// and codes flip less.
class BilinearBins {
 public:
  BilinearBins(double* bins, const SpinImageOptions& options)
      : bins_(bins), na_(options.alpha_bins), nb_(options.beta_bins) {}

  /// `a` is alpha / rho.
  void add(double a, double beta, double w) const {
    const double fa = std::clamp(a * na_ - 0.5, 0.0, na_ - 1.0);
    const double fb = std::clamp((beta + 1.0) * 0.5 * nb_ - 0.5, 0.0, nb_ - 1.0);
    const int a0 = std::min(static_cast<int>(fa), na_ - 1),
              b0 = std::min(static_cast<int>(fb), nb_ - 1);
    const int a1 = std::min(a0 + 1, na_ - 1), b1 = std::min(b0 + 1, nb_ - 1);
    const double ta = fa - a0, tb = fb - b0;
    bins_[a0 * nb_ + b0] += w * (1 - ta) * (1 - tb);
    bins_[a0 * nb_ + b1] += w * (1 - ta) * tb;
    bins_[a1 * nb_ + b0] += w * ta * (1 - tb);
    bins_[a1 * nb_ + b1] += w * ta * tb;
  }

 private:
  double* bins_;
  int na_, nb_;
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
  std::vector<double> image(static_cast<std::size_t>(options.alpha_bins) * options.beta_bins, 0.0);
  const BilinearBins bins(image.data(), options);
  double total = 0.0;
  const double rho = shingle.rho;
  shingle.for_each_point(measure, rho, [&](int i) {
    const Eigen::Vector3d y = measure.points[i] - shingle.centre;
    const double r2 = y.squaredNorm();
    if (r2 <= 0) return;
    const double along = normal.dot(y);
    const double alpha = std::sqrt(std::max(0.0, r2 - along * along));
    const double beta = options.beta == SpinBeta::Angle ? along / std::sqrt(r2) : along / rho;
    bins.add(alpha / rho, beta, measure.weights[i]);
    total += measure.weights[i];
  });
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
