#include "shapeprint/applications/fit_fragments.h"

#include <Eigen/LU>

#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/points_near.h"
#include "shapeprint/pipeline/fingerprint_shape.h"

namespace shapeprint {

RegistrationOptions fragment_registration_defaults() {
  RegistrationOptions r;
  r.min_fitness = 0.1;
  return r;
}

BatchOptions fragment_batch_defaults() {
  BatchOptions b;
  make_fragments_preset(b.request);
  return b;
}

namespace {

/// B's complement fingerprint against A's, and B (normals flipped) registered onto A.
FragmentFit fit_b_onto_a(const Surface& a, const Surface& b, const FingerprintParams& params,
                         const FragmentOptions& options) {
  FragmentFit out;
  FingerprintParams complement = params;
  complement.shingles.flip_normals = true;
  const Fingerprint fa = fingerprint_surface(a, params, nullptr, {}, options.limits);
  const Fingerprint fb = fingerprint_surface(b, complement, nullptr, {}, options.limits);
  out.hints = overlap_hints(fa, fb);
  out.plain_resemblance =
      estimate_resemblance(fa, fingerprint_surface(b, params, nullptr, {}, options.limits))
          .resemblance;
  const double rho = params.shingles.rho;
  out.consistent = consistent_matches(out.hints.matches, rho / 2);
  const std::vector<Eigen::Vector3d> centres_a = matched_centres(out.consistent, true);
  const std::vector<Eigen::Vector3d> centres_b = matched_centres(out.consistent, false);

  // B's complement: its outward normals flipped, so that its fracture face meets A's with
  // normals agreeing.
  out.points_a = as_oriented_cloud(a);
  out.points_b = as_oriented_cloud(b);
  for (Eigen::Vector3d& n : out.points_b.normals) n = -n;
  RegistrationOptions registration = options.registration;
  if (!(registration.voxel_size > 0))
    registration.voxel_size = default_voxel_size(std::vector<Surface>{a, b});
  out.voxel_size = registration.voxel_size;
  out.registration =
      register_pair(out.points_b, out.points_a, points_near(out.points_b.vertices, centres_b, rho),
                    points_near(out.points_a.vertices, centres_a, rho), registration);
  return out;
}

}  // namespace

FragmentFit fit_fragments(const Surface& a, const Surface& b, const FingerprintParams& params,
                          const FragmentOptions& options) {
  FragmentFit forward = fit_b_onto_a(a, b, params, options);
  if (forward.registration.accepted) return forward;
  FragmentFit swapped = fit_b_onto_a(b, a, params, options);
  if (!swapped.registration.accepted) {
    forward.swapped_refusal = swapped.registration.refusal;
    return forward;
  }
  // A's complement onto B is B's complement onto A inverted; the clouds go back to their roles.
  swapped.roles_swapped = true;
  swapped.registration.source_to_target = swapped.registration.source_to_target.inverse().eval();
  std::swap(swapped.points_a, swapped.points_b);
  for (Eigen::Vector3d& n : swapped.points_a.normals) n = -n;
  for (Eigen::Vector3d& n : swapped.points_b.normals) n = -n;
  return swapped;
}

}  // namespace shapeprint
