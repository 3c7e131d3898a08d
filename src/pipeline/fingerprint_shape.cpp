#include "shapeprint/pipeline/fingerprint_shape.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <filesystem>
#include <unordered_set>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/hashing/rabin_hash.h"
#include "shapeprint/sampling/sample_surface.h"
#include "shapeprint/shingles/shingle.h"
#include "shapeprint/signatures/spin_image.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

namespace shapeprint {
namespace {

class StageTimer {
 public:
  explicit StageTimer(double* sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    if (sink_)
      *sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* sink_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

ShapeSignatures compute_signatures(const Surface& surface, const FingerprintParams& params,
                                   StageTimes* times, const ShingleProgress& progress,
                                   const ResourceLimits& limits) {
  if (params.algorithm != kAlgorithmVersion)
    throw IncompatibleError(surface.name + ": parameters of algorithm " +
                            std::to_string(params.algorithm) + ", and this build computes only " +
                            std::to_string(kAlgorithmVersion));
  ShapeSignatures out;
  SurfaceMeasure measure;
  {
    StageTimer timer(times ? &times->sampling : nullptr);
    require_within_limits(surface.name, estimate_resources(surface, params), params, limits);
    measure = build_surface_measure(surface, params.measure, anchor_rule(params.sampling));
    require_within_limits(surface.name, estimate_resources(measure, params), params, limits);
    out.samples = sample_surface(surface, measure, params.sampling, params.seed);
    out.area = measure.area;
    if (out.samples.empty())
      throw InputError(surface.name,
                       "surface of area " + significant(measure.area) +
                           " gets no samples at delta = " + significant(params.sampling.delta) +
                           "; choose a smaller delta");
  }
  {
    StageTimer timer(times ? &times->spin_images : nullptr);
    const std::size_t n = out.samples.size();
    out.normals.resize(n);
    out.images.resize(n);
    out.signatures.resize(n);
    tbb::enumerable_thread_specific<ShingleExtractor> extractors(std::cref(measure));
    const SignProjections projections(params.spin.alpha_bins * params.spin.beta_bins,
                                      params.signature.projection_bits, params.seed);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const SurfacePoint& p = out.samples[i];
        const Shingle& shingle = extractors.local().extract(p, params.shingles.rho);
        Eigen::Vector3d normal =
            shingle_normal(measure, shingle, params.shingles.normal_radius, p.normal);
        if (params.shingles.flip_normals) normal = -normal;
        out.normals[i] = normal;
        out.images[i] = spin_image(measure, shingle, normal, params.spin);
        out.signatures[i] = params.signature.code == SignatureCode::SignProjections
                                ? projections(out.images[i])
                                : quantise_spin_image(out.images[i], params.spin);
      }
      if (progress) progress(range.size(), n);
    });
  }
  {
    StageTimer timer(times ? &times->rabin : nullptr);
    const RabinHash rabin(params.rabin.bits, params.rabin.polynomial);
    out.hashes.resize(out.signatures.size());
    tbb::parallel_for(std::size_t{0}, out.signatures.size(),
                      [&](std::size_t i) { out.hashes[i] = rabin(out.signatures[i]); });
  }
  return out;
}

Fingerprint make_fingerprint(const ShapeSignatures& signatures, const FingerprintParams& params,
                             const std::string& name, StageTimes* times) {
  StageTimer timer(times ? &times->min_hash : nullptr);
  Fingerprint fp;
  fp.params = params;
  fp.name = name;
  fp.area = signatures.area;
  fp.num_shingles = signatures.hashes.size();
  fp.num_distinct =
      std::unordered_set<std::uint64_t>(signatures.hashes.begin(), signatures.hashes.end()).size();
  fp.entries = min_hash(signatures.hashes, signatures.samples, signatures.normals,
                        MinHashFamily(params.m, params.seed));
  return fp;
}

Fingerprint fingerprint_surface(const Surface& surface, const FingerprintParams& params,
                                StageTimes* times, const ShingleProgress& progress,
                                const ResourceLimits& limits) {
  return make_fingerprint(compute_signatures(surface, params, times, progress, limits), params,
                          shape_name(surface.name), times);
}

std::string shape_name(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

}  // namespace shapeprint
