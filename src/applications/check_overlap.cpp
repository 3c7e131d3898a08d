#include "shapeprint/applications/check_overlap.h"

#include "shapeprint/alignment/free_space.h"
#include "shapeprint/geometry/points_near.h"
#include "shapeprint/pipeline/parameters.h"

namespace shapeprint {
namespace {

OverlapRegion region_of(const Surface& surface, const std::vector<MatchedShingle>& all,
                        const std::vector<MatchedShingle>& consistent, bool side_a, double rho) {
  auto centres = [&](const std::vector<MatchedShingle>& matches) {
    std::vector<Eigen::Vector3d> out;
    for (const MatchedShingle& m : matches)
      out.push_back((side_a ? m.centre_a : m.centre_b).cast<double>());
    return out;
  };
  OverlapRegion r;
  r.consistent = points_near(surface.vertices, centres(consistent), rho);
  r.matched = points_near(surface.vertices, centres(all), rho);
  std::size_t inside = 0;
  for (bool in : r.consistent) inside += in;
  r.share = static_cast<double>(inside) / std::max<std::size_t>(1, r.consistent.size());
  return r;
}

}  // namespace

OverlapCheck check_overlap(const Fingerprint& a, const Fingerprint& b, const Surface* surface_a,
                           const Surface* surface_b, const OverlapCheckOptions& options) {
  OverlapCheck out;
  out.hints = overlap_hints(a, b);
  out.verified = verify_matches(out.hints, options.verify);
  if (surface_a && surface_b && out.verified.inliers >= kMinMotionInliers) {
    RegistrationOptions registration = options.registration;
    if (!(registration.voxel_size > 0))
      registration.voxel_size = default_voxel_size(std::vector<Surface>{*surface_a, *surface_b});
    out.checked =
        check_guess(as_oriented_cloud(*surface_a), as_oriented_cloud(*surface_b), registration,
                    out.verified.a_to_b, own_view(*surface_a), own_view(*surface_b));
  }
  const double rho = a.params.shingles.rho;
  out.consistent = consistent_matches(out.hints.matches, rho / 2);
  if (options.regions) {
    if (surface_a)
      out.region_a = region_of(*surface_a, out.hints.matches, out.consistent, true, rho);
    if (surface_b)
      out.region_b = region_of(*surface_b, out.hints.matches, out.consistent, false, rho);
  }
  return out;
}

double checked_fitness(const OverlapCheck& check) {
  return check.checked && check.checked->accepted ? check.checked->fitness : 0.0;
}

}  // namespace shapeprint
