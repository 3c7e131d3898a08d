// Overlap, alignment and authentication: what the `overlap`, `align` and `verify` commands
// compute, with the rigid motions as 4 x 4 numpy arrays.
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/authenticate.h"
#include "shapeprint/io/read_surface.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

py::dict overlap(const py::object& a, const py::object& b, int m) {
  std::vector<Fingerprint> fps;
  if (py::isinstance<Fingerprint>(a) && py::isinstance<Fingerprint>(b)) {
    fps = {a.cast<Fingerprint>(), b.cast<Fingerprint>()};
  } else {
    FingerprintRequest r;
    r.m = m;
    fps = fingerprints_of(py::make_tuple(a, b), r);
  }
  VerifiedOverlap verified;
  {
    const py::gil_scoped_release release;
    VerifyOptions options;
    options.tolerance = 2 * fps[0].params.sampling.delta;
    verified = verify_matches(overlap_hints(fps[0], fps[1]), options);
  }
  py::dict out;  // the summary fields of `overlap --json`
  out["resemblance"] = verified.resemblance.resemblance;
  out["matches"] = verified.resemblance.matches;
  out["verified"] = verified.verified;
  out["inliers"] = verified.inliers;
  out["a_to_b"] = matrix_of(verified.a_to_b);
  return out;
}

py::dict align(const py::iterable& scans, int m, int max_registrations, int refinement_rounds,
               double min_stability) {
  const std::vector<Surface> surfaces = surfaces_of(scans);
  if (surfaces.size() < 2) throw std::invalid_argument("align needs at least two scans");
  ParameterRequest preset;
  make_alignment_preset(preset);
  FingerprintRequest r;
  r.m = m;
  r.preset = "shape";  // the alignment preset, not the scan one
  const std::vector<Fingerprint> fps = fingerprints_of(surfaces, r, preset);
  AlignmentOptions options;
  options.max_registrations = max_registrations;
  options.refinement.rounds = refinement_rounds;
  options.registration.min_stability = min_stability;
  options.registration.voxel_size = default_voxel_size(surfaces);
  ScanAlignment alignment;
  {
    const py::gil_scoped_release release;
    alignment = align_scans(surfaces, fps, options);
  }
  py::list transforms;
  for (const Eigen::Matrix4d& t : alignment.to_common) transforms.append(matrix_of(t));
  py::dict out;
  out["transforms"] = transforms;
  out["components"] = alignment.components;
  out["registrations"] = alignment.attempts.size();
  out["refined_poses"] = alignment.refined_poses;
  const std::vector<std::vector<double>>& shares = alignment.overlaps;
  const auto n = static_cast<py::ssize_t>(shares.size());
  py::array_t<double> overlaps({n, n});
  for (std::size_t i = 0; i < shares.size(); ++i)
    for (std::size_t j = 0; j < shares.size(); ++j) overlaps.mutable_at(i, j) = shares[i][j];
  out["overlaps"] = overlaps;
  return out;
}

py::dict verify(const Fingerprint& original, const py::object& suspect) {
  const std::vector<Surface> surfaces = surfaces_of(py::make_tuple(suspect));
  Authentication a;
  {
    const py::gil_scoped_release release;
    a = authenticate(original, surfaces[0]);
  }
  std::size_t counts[3] = {0, 0, 0};
  for (RegionStatus s : a.vertex_status) ++counts[static_cast<int>(s)];
  const double n = static_cast<double>(a.vertex_status.size());
  py::dict out;  // the fields of `verify --json`
  out["resemblance"] = a.resemblance.resemblance;
  out["matches"] = a.resemblance.matches;
  out["m"] = a.resemblance.m;
  out["unchanged_vertices"] = counts[1] / n;
  out["changed_vertices"] = counts[2] / n;
  out["unknown_vertices"] = counts[0] / n;
  return out;
}

}  // namespace

void bind_alignment(py::module_& m) {
  m.def("overlap", &overlap, py::arg("a"), py::arg("b"), py::arg("m") = 1000,
        "How much two shapes overlap: resemblance, and the share of agreeing min-hashes whose "
        "shingles one rigid motion (a_to_b, 4 x 4) carries onto each other. Fingerprints, or "
        "Surfaces / files fingerprinted with shared parameters.");
  m.def("align", &align, py::arg("scans"), py::arg("m") = 1000, py::arg("max_registrations") = 0,
        py::arg("refinement_rounds") = RefinementOptions{}.rounds,
        py::arg("min_stability") = RegistrationOptions{}.min_stability,
        "Aligns range scans (Surfaces or files) as `shapeprint align` does: per scan the 4 x 4 "
        "motion into the frame of its component's first scan, the components, and overlaps[i][j], "
        "the share of scan i on scan j in those poses; "
        "refinement_rounds times at the end every scan is registered again onto all the others "
        "of its component (0: not); pairs whose overlap holds the pose less firmly than "
        "min_stability (scans that can slide on each other) are not joined (0: they are).");
  m.def("verify", &verify, py::arg("original"), py::arg("suspect"),
        "Authenticates a suspect mesh (Surface or file) against an original's (fragile) "
        "fingerprint: resemblance and the shares of unchanged, changed and uncovered vertices.");
}

}  // namespace shapeprint::python
