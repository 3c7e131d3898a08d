// Whether two shapes are the same surface in a given motion, measured on the surfaces
// themselves: what decides a pair whose fingerprints match only weakly (a noisy or re-sampled
// copy shares few shingles, yet the few that fit one motion give the copy's motion).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// Points spread over a surface by area, each with its unit normal.
struct OrientedPoints {
  std::vector<Eigen::Vector3d> points, normals;
};

/// `count` points of `surface` times `scale`: on a mesh drawn uniformly by area (the same points
/// for the same mesh and seed, whatever the thread), with their triangles' normals; on a cloud at
/// most `count` of its points with their normals, spread through their order.
OrientedPoints area_sample(const Surface& surface, std::size_t count, double scale,
                           std::uint64_t seed = 1);

struct SurfaceAgreementOptions {
  /// Lengths in the points' units (find_duplicates compares unit-diagonal shapes).
  double icp_distance = 0.02;    ///< ICP (point-to-plane) pairs points this close
  int icp_iterations = 30;       ///< at most this many ICP steps
  double plane_distance = 0.01;  ///< a point agrees within this of its partner's tangent plane
  double max_distance = 0.03;    ///< and its partner (nearest point of the other) this close
  /// Each point's tangent plane from the principal axes of its this many nearest points (0: the
  /// given normals): a noisy mesh's triangles tilt at random, the surface at this scale does not.
  int normal_neighbours = 20;
};

struct SurfaceAgreement {
  /// The smaller of the two shares: of a's points (moved) that agree with b, of b's that agree
  /// with a (moved back). 1 for the same surface sampled twice, near 0 for unrelated shapes.
  double share = 0;
  Eigen::Matrix4d a_to_b = Eigen::Matrix4d::Identity();  ///< scaled and refined from the guess
};

/// Scales `a_to_b` (rigid, or a reflection and a rigid motion) so that the moved a has b's RMS
/// radius (shapes normalised by their bounding boxes differ in size when noise moves the box),
/// refines it by point-to-plane ICP, then
/// measures how much of each shape lies on the other, both with the tangent planes of
/// `normal_neighbours`. Repeats exactly for the same input.
SurfaceAgreement surface_agreement(const OrientedPoints& a, const OrientedPoints& b,
                                   const Eigen::Matrix4d& a_to_b,
                                   const SurfaceAgreementOptions& options = {});

}  // namespace shapeprint
