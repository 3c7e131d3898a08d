// The whole data flow for one shape: surface -> samples -> shingles -> signatures -> hashes ->
// fingerprint (paper, Figure 1).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/geometry/surface_point.h"
#include "shapeprint/pipeline/resource_limits.h"
#include "shapeprint/signatures/signature.h"

namespace shapeprint {

/// Wall-clock seconds per stage (the paper's Table 1).
struct StageTimes {
  double sampling = 0;     ///< quadrature points, graph and sample placement with repulsion
  double spin_images = 0;  ///< shingle extraction and spin images
  double rabin = 0;        ///< hashing the signatures
  double min_hash = 0;     ///< the m permutations
};

struct ShapeSignatures {
  double area = 0.0;
  std::vector<SurfacePoint> samples;        ///< shingle centres p_i
  std::vector<Eigen::Vector3d> normals;     ///< n_i used for each spin image (after any flip)
  std::vector<std::vector<double>> images;  ///< spin images (area fractions per bin)
  std::vector<Signature> signatures;        ///< their codes (quantised or sign projections)
  std::vector<std::uint64_t> hashes;        ///< Rabin hashes of the signatures
};

/// Called from worker threads as shingles are finished: (shingles just done, total shingles).
using ShingleProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Samples, shingles, signatures and hashes of `surface` with resolved `params`. Throws
/// ResourceError, before allocating, when the request would exceed `limits`.
ShapeSignatures compute_signatures(const Surface& surface, const FingerprintParams& params,
                                   StageTimes* times = nullptr,
                                   const ShingleProgress& progress = {},
                                   const ResourceLimits& limits = {});

/// Min-hashes the signatures into a fingerprint named `name`.
Fingerprint make_fingerprint(const ShapeSignatures& signatures, const FingerprintParams& params,
                             const std::string& name, StageTimes* times = nullptr);

/// compute_signatures + make_fingerprint; the name is the surface's file name without extension.
Fingerprint fingerprint_surface(const Surface& surface, const FingerprintParams& params,
                                StageTimes* times = nullptr, const ShingleProgress& progress = {},
                                const ResourceLimits& limits = {});

/// "dir/bunny.ply" -> "bunny".
std::string shape_name(const std::string& path);

}  // namespace shapeprint
