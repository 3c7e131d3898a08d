#include "shapeprint/applications/authenticate.h"

#include <open3d/geometry/KDTreeFlann.h>

#include "shapeprint/pipeline/fingerprint_shape.h"

namespace shapeprint {

Authentication authenticate(const Fingerprint& original, const Surface& suspect) {
  Authentication out;
  out.suspect = fingerprint_surface(suspect, original.params);
  out.resemblance = estimate_resemblance(original, out.suspect);

  Eigen::MatrixXd points(3, static_cast<Eigen::Index>(suspect.vertices.size()));
  for (std::size_t i = 0; i < suspect.vertices.size(); ++i)
    points.col(static_cast<Eigen::Index>(i)) = suspect.vertices[i];
  const open3d::geometry::KDTreeFlann tree(points);
  out.vertex_status.assign(suspect.vertices.size(), RegionStatus::Unknown);
  std::vector<int> index;
  std::vector<double> distance2;
  // Agreeing shingles first, so that a vertex in both kinds ends up Unchanged: an agreeing
  // shingle vouches for all of its surface, a disagreeing one only says something in it changed.
  for (bool agreeing : {true, false})
    for (std::size_t j = 0; j < original.entries.size(); ++j) {
      const MinHashEntry &a = original.entries[j], &b = out.suspect.entries[j];
      if ((a.hash == b.hash && a.occurrence == b.occurrence) != agreeing) continue;
      tree.SearchRadius(Eigen::Vector3d(b.centre.cast<double>()), original.params.shingles.rho,
                        index, distance2);
      for (int v : index) {
        RegionStatus& status = out.vertex_status[v];
        if (agreeing)
          status = RegionStatus::Unchanged;
        else if (status == RegionStatus::Unknown)
          status = RegionStatus::Changed;
      }
    }
  return out;
}

RegionShares region_shares(const std::vector<RegionStatus>& vertex_status) {
  std::size_t counts[3] = {0, 0, 0};
  for (RegionStatus s : vertex_status) ++counts[static_cast<int>(s)];
  const double n = static_cast<double>(vertex_status.size());
  if (vertex_status.empty()) return {};
  return {counts[static_cast<int>(RegionStatus::Unchanged)] / n,
          counts[static_cast<int>(RegionStatus::Changed)] / n,
          counts[static_cast<int>(RegionStatus::Unknown)] / n};
}

}  // namespace shapeprint
