// Overlap, alignment, fragments and authentication: the workflows of `overlap`, `align`,
// `fragments` and `verify` (include/shapeprint/applications/), with their options as classes
// whose fields can be read and set, and the rigid motions as 4 x 4 numpy arrays.
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "shapeprint/applications/align_scan_set.h"
#include "shapeprint/applications/authenticate.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/fit_fragments.h"
#include "shapeprint/fingerprint/fingerprint_file.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

/// An options class's __repr__: its name and `fields`, as it would be constructed.
auto fields_repr(std::string name, std::vector<std::string> fields) {
  return [name = std::move(name), fields = std::move(fields)](const py::object& self) {
    std::string out = "shapeprint." + name + "(";
    for (std::size_t i = 0; i < fields.size(); ++i)
      out += (i ? ", " : "") + fields[i] + "=" +
             py::repr(self.attr(fields[i].c_str())).cast<std::string>();
    return out + ")";
  };
}

/// An n x n table as a numpy array.
py::array_t<double> square_array(const std::vector<std::vector<double>>& table) {
  const auto n = static_cast<py::ssize_t>(table.size());
  py::array_t<double> out({n, n});
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < n; ++j) out.mutable_at(i, j) = table[i][j];
  return out;
}

py::dict overlap(const py::object& a, const py::object& b, int m, bool register_shapes) {
  std::vector<Fingerprint> fps;
  std::vector<Surface> surfaces;
  if (py::isinstance<Fingerprint>(a) && py::isinstance<Fingerprint>(b)) {
    fps = {a.cast<Fingerprint>(), b.cast<Fingerprint>()};
  } else {
    surfaces = surfaces_of(py::make_tuple(a, b));
    FingerprintRequest r;
    r.m = m;
    fps = fingerprints_of(surfaces, r);
  }
  if (register_shapes && surfaces.empty())
    throw std::invalid_argument("overlap: register=True needs shapes, not Fingerprints");
  OverlapCheckOptions options;
  options.register_shapes = register_shapes;
  OverlapCheck check;
  {
    const py::gil_scoped_release release;
    check = check_overlap(fps[0], fps[1], surfaces.empty() ? nullptr : &surfaces[0],
                          surfaces.empty() ? nullptr : &surfaces[1], options);
  }
  py::dict out;  // the summary fields of `overlap --json`
  out["resemblance"] = check.hints.resemblance.resemblance;
  out["matches"] = check.hints.resemblance.matches;
  out["verified"] = check.surface.overlap;
  out["verified_a_to_b"] = matrix_of(check.surface.a_to_b);
  out["verified_a_to_b_trusted"] = trusts_motion(check.surface);
  out["consensus"] = check.verified.verified;
  out["inliers"] = check.verified.inliers;
  out["a_to_b"] = matrix_of(check.verified.a_to_b);
  if (check.checked) {
    out["checked"] = checked_fitness(check);
    out["checked_a_to_b"] = matrix_of(check.checked->source_to_target);
  }
  if (check.registered) {
    out["registered"] = registered_fitness(check);
    out["registered_a_to_b"] = matrix_of(check.registered->source_to_target);
    out["registered_refusal"] = to_string(check.registered->refusal);
    out["registered_overlap"] = check.registered_overlap;
    out["evidence"] = overlap_evidence(check);
  }
  return out;
}

py::dict align(const py::iterable& scans, int m, const std::optional<AlignmentOptions>& given,
               std::optional<int> max_registrations, std::optional<int> refinement_rounds,
               std::optional<double> min_stability) {
  require_list(scans, "align");
  const std::vector<Surface> surfaces = surfaces_of(scans);
  ScanSetOptions options;
  options.batch.request.base.m = m;
  options.require_unique_names = false;  // results are by position, not by name
  if (given) options.alignment = *given;
  if (max_registrations) options.alignment.max_registrations = *max_registrations;
  if (refinement_rounds) options.alignment.refinement.rounds = *refinement_rounds;
  if (min_stability) options.alignment.registration.min_stability = *min_stability;
  ScanSetAlignment set;
  {
    const py::gil_scoped_release release;
    set = align_scan_set(surfaces, options);
  }
  const ScanAlignment& alignment = set.alignment;
  py::list transforms;
  for (const Eigen::Matrix4d& t : alignment.to_common) transforms.append(matrix_of(t));
  py::dict out;
  out["transforms"] = transforms;
  out["components"] = alignment.components;
  out["registrations"] = alignment.attempts.size();
  out["accepted"] = set.accepted;
  out["refined_poses"] = alignment.refined_poses;
  out["voxel"] = set.voxel_size;
  out["confidence"] = alignment.confidence;
  py::list apart;  // as alignment.json's: components by size, with why each stayed apart
  for (std::size_t k = 0; k < set.components_by_size.size() && set.components_by_size.size() > 1;
       ++k) {
    py::dict component;
    component["scans"] = set.components_by_size[k];
    component["reason"] = set.apart_reasons[k];
    apart.append(component);
  }
  out["apart"] = apart;
  out["overlaps"] = square_array(alignment.overlaps);
  out["overlap_evidence"] = square_array(overlap_evidence(set));
  return out;
}

py::dict fragments(const py::object& a, const py::object& b, int m,
                   const std::optional<RegistrationOptions>& registration) {
  const std::vector<Surface> surfaces = surfaces_of(py::make_tuple(a, b));
  FingerprintRequest r;
  r.m = m;
  const BatchParameters parameters =
      resolve_batch(surfaces, batch_options_of(r, fragment_batch_defaults().request));
  if (parameters.scales.size() != 1)
    throw std::invalid_argument("fragments uses one scale: give one rho");
  FragmentOptions options;
  if (registration) options.registration = *registration;
  FragmentFit fit;
  {
    const py::gil_scoped_release release;
    fit = fit_fragments(surfaces[0], surfaces[1], parameters.scales[0], options);
  }
  py::dict out;  // the fields of `fragments --json`
  out["complement_resemblance"] = fit.hints.resemblance.resemblance;
  out["plain_resemblance"] = fit.plain_resemblance;
  out["matched_pairs"] = fit.hints.matches.size();
  out["consistent_pairs"] = fit.consistent.size();
  out["transform"] = matrix_of(fit.registration.source_to_target);
  out["fitness"] = fit.registration.fitness;
  out["rmse"] = fit.registration.rmse;
  out["normal_agreement"] = fit.registration.normal_agreement;
  out["stability"] = fit.registration.stability;
  out["fitted"] = fit.registration.accepted;
  return out;
}

py::dict verify(const py::object& original_item, const py::object& suspect) {
  const Fingerprint original = py::isinstance<Fingerprint>(original_item)
                                   ? original_item.cast<Fingerprint>()
                                   : read_fingerprint(path_of(original_item));
  const std::vector<Surface> surfaces = surfaces_of(py::make_tuple(suspect));
  Authentication a;
  {
    const py::gil_scoped_release release;
    a = authenticate(original, surfaces[0]);
  }
  const RegionShares shares = region_shares(a.vertex_status);
  const std::vector<RegionStatus> per_input_vertex =
      input_vertex_status(a.vertex_status, surfaces[0]);
  py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(per_input_vertex.size()));
  for (std::size_t i = 0; i < per_input_vertex.size(); ++i)
    status.mutable_at(i) = static_cast<std::uint8_t>(per_input_vertex[i]);
  py::dict out;  // the fields of `verify --json`, and the status of every vertex
  out["resemblance"] = a.resemblance.resemblance;
  out["matches"] = a.resemblance.matches;
  out["m"] = a.resemblance.m;
  out["unchanged_vertices"] = shares.unchanged;
  out["changed_vertices"] = shares.changed;
  out["unknown_vertices"] = shares.unknown;
  out["vertex_status"] = status;
  return out;
}

void bind_options(py::module_& m) {
  py::class_<RegistrationOptions>(m, "RegistrationOptions",
                                  "How a pair of scans is registered and when a pose is accepted "
                                  "(lengths in voxels); alignment/register_pair.h documents each.")
      .def(py::init<>())
      .def_readwrite("voxel_size", &RegistrationOptions::voxel_size)
      .def_readwrite("feature_radius", &RegistrationOptions::feature_radius)
      .def_readwrite("normal_radius", &RegistrationOptions::normal_radius)
      .def_readwrite("ransac_distance", &RegistrationOptions::ransac_distance)
      .def_readwrite("ransac_iterations", &RegistrationOptions::ransac_iterations)
      .def_readwrite("ransac_confidence", &RegistrationOptions::ransac_confidence)
      .def_readwrite("icp_distance", &RegistrationOptions::icp_distance)
      .def_readwrite("polish_width", &RegistrationOptions::polish_width)
      .def_readwrite("min_fitness", &RegistrationOptions::min_fitness)
      .def_readwrite("max_rmse", &RegistrationOptions::max_rmse)
      .def_readwrite("min_normal_agreement", &RegistrationOptions::min_normal_agreement)
      .def_readwrite("min_stability", &RegistrationOptions::min_stability)
      .def_readwrite("max_free_space_violation", &RegistrationOptions::max_free_space_violation)
      .def_readwrite("free_space_tolerance", &RegistrationOptions::free_space_tolerance)
      .def_readwrite("confident_fitness", &RegistrationOptions::confident_fitness)
      .def_readwrite("ambiguity_ratio", &RegistrationOptions::ambiguity_ratio)
      .def_readwrite("distinct_rotation_deg", &RegistrationOptions::distinct_rotation_deg)
      .def_readwrite("distinct_shift", &RegistrationOptions::distinct_shift)
      .def_readwrite("min_hint_points", &RegistrationOptions::min_hint_points)
      .def_readwrite("seed", &RegistrationOptions::seed)
      .def("__repr__",
           fields_repr("RegistrationOptions",
                       {"voxel_size", "min_fitness", "max_rmse", "min_normal_agreement",
                        "min_stability", "max_free_space_violation", "ambiguity_ratio"}));
  py::class_<RefinementOptions>(m, "RefinementOptions",
                                "The joint refinement at the end of an alignment.")
      .def(py::init<>())
      .def_readwrite("rounds", &RefinementOptions::rounds)
      .def_readwrite("voxel_scale", &RefinementOptions::voxel_scale)
      .def("__repr__", fields_repr("RefinementOptions", {"rounds", "voxel_scale"}));
  py::class_<AlignmentOptions>(m, "AlignmentOptions",
                               "The fingerprint-guided alignment; alignment/align_scans.h "
                               "documents each field.")
      .def(py::init<>())
      .def_readwrite("registration", &AlignmentOptions::registration)
      .def_readwrite("hint_radius", &AlignmentOptions::hint_radius)
      .def_readwrite("min_resemblance", &AlignmentOptions::min_resemblance)
      .def_readwrite("max_registrations", &AlignmentOptions::max_registrations)
      .def_readwrite("start_from_verified", &AlignmentOptions::start_from_verified)
      .def_readwrite("check_guesses", &AlignmentOptions::check_guesses)
      .def_readwrite("rank_by_verified_overlap", &AlignmentOptions::rank_by_verified_overlap)
      .def_readwrite("refinement", &AlignmentOptions::refinement)
      .def_readwrite("remember_refusals", &AlignmentOptions::remember_refusals)
      .def("__repr__",
           fields_repr("AlignmentOptions",
                       {"registration", "hint_radius", "min_resemblance", "max_registrations",
                        "start_from_verified", "check_guesses", "rank_by_verified_overlap",
                        "refinement", "remember_refusals"}));
}

}  // namespace

void bind_alignment(py::module_& m) {
  bind_options(m);
  m.def("overlap", &overlap, py::arg("a"), py::arg("b"), py::arg("m") = 1000,
        py::arg("register") = false,
        "How much two shapes overlap: resemblance; `verified`, the smaller share of either "
        "side's shingle centres that the best motion their matches propose (verified_a_to_b, "
        "4 x 4) lays on the other's surface; and `consensus`, the share of agreeing min-hashes "
        "whose shingles one rigid motion (a_to_b) carries onto each other. Fingerprints, or "
        "Surfaces / files fingerprinted with shared parameters; for shapes also `checked`, the "
        "fitness after ICP from that motion when it passes align's test (else 0), and its pose "
        "`checked_a_to_b`; with register=True (shapes only, seconds) `registered`, the fitness "
        "of the pair registered as align registers it when the pose passes every test (else 0), "
        "`registered_a_to_b`, `registered_refusal` ('' when accepted), `registered_overlap` (the "
        "overlap measured in an accepted pose, else 0) and `evidence` (registered_overlap when "
        "accepted, else consensus).");
  m.def("align", &align, py::arg("scans"), py::arg("m") = 1000, py::arg("options") = py::none(),
        py::arg("max_registrations") = py::none(), py::arg("refinement_rounds") = py::none(),
        py::arg("min_stability") = py::none(),
        "Aligns range scans (Surfaces or files) as `shapeprint align` does: per scan the 4 x 4 "
        "motion into the frame of its component's first scan, the components, and overlaps[i][j], "
        "the share of scan i on scan j in those poses. `options` (AlignmentOptions) sets every "
        "field; max_registrations, refinement_rounds (0: no joint refinement at the end) and "
        "min_stability (0: scans that can slide on each other are joined too) override its "
        "fields of those names.");
  m.def("fragments", &fragments, py::arg("a"), py::arg("b"), py::arg("m") = 1000,
        py::arg("registration") = py::none(),
        "Fits fragment b onto fragment a (Surfaces or files) as `shapeprint fragments` does: b's "
        "complement fingerprint finds where it mates with a, a registration fits it. The fields "
        "of `fragments --json`, transform (b into a) as a 4 x 4 array; `registration` "
        "(RegistrationOptions) defaults to min_fitness 0.1.");
  m.def("verify", &verify, py::arg("original"), py::arg("suspect"),
        "Authenticates a suspect mesh (Surface or file) against an original's fingerprint made "
        "with preset='fragile' (a Fingerprint or a .fp file; any other is refused): resemblance, "
        "the shares of unchanged, changed and uncovered vertices, and "
        "vertex_status per vertex of the suspect as given (its file's or arrays' numbering, "
        "vertices that cleaning dropped 0; 0 not covered, 1 unchanged, 2 changed).");
}

}  // namespace shapeprint::python
