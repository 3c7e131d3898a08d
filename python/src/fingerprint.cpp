// Fingerprints: computed from a surface or a file, compared, saved and loaded as `.fp` files; the
// min-hash entries as numpy arrays and the parameters as a dict.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "arrays.h"
#include "bindings.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace

std::vector<Surface> surfaces_of(const py::handle& items) {
  std::vector<Surface> out;
  for (const py::handle item : items) {
    if (py::isinstance<Surface>(item)) {
      out.push_back(item.cast<const Surface&>());
      continue;
    }
    const std::string path = py::str(item);  // a str or a pathlib.Path
    const py::gil_scoped_release release;
    out.push_back(read_surface(path));
  }
  return out;
}

std::vector<Fingerprint> fingerprints_of(const std::vector<Surface>& surfaces,
                                         const FingerprintRequest& r, ParameterRequest request) {
  request.delta = r.delta;
  request.rho = r.rho;
  request.base.m = r.m;
  request.base.seed = r.seed;
  const bool all_scans =
      std::all_of(surfaces.begin(), surfaces.end(), [](const Surface& s) { return s.single_view; });
  if (r.preset == "fragile")
    make_fragile(request);
  else if (r.preset == "scan" || (r.preset == "auto" && all_scans && !r.delta && !r.rho))
    make_scan_preset(request);
  else if (r.preset != "auto" && r.preset != "shape")
    throw std::invalid_argument("preset must be 'auto', 'shape', 'scan' or 'fragile', not '" +
                                r.preset + "'");
  // Shared absolute lengths, from the largest shape, as the CLI resolves several inputs.
  const FingerprintParams params = resolve_parameters(request, reference_diagonal(surfaces));
  const ResourceLimits limits = r.allow_large ? ResourceLimits::unlimited() : ResourceLimits{};
  const py::gil_scoped_release release;
  std::vector<Fingerprint> out;
  for (const Surface& s : surfaces)
    out.push_back(fingerprint_surface(s, params, nullptr, {}, limits));
  return out;
}

std::vector<Fingerprint> fingerprints_of(const py::handle& items, const FingerprintRequest& r,
                                         const ParameterRequest& request) {
  return fingerprints_of(surfaces_of(items), r, request);
}

namespace {

py::dict entries_of(const Fingerprint& fp) {
  const std::size_t n = fp.entries.size();
  py::array_t<std::uint64_t> hashes(n);
  py::array_t<std::uint32_t> multiplicities(n), occurrences(n), shingles(n);
  std::vector<Eigen::Vector3f> centres(n), normals(n);
  for (std::size_t j = 0; j < n; ++j) {
    const MinHashEntry& e = fp.entries[j];
    hashes.mutable_at(j) = e.hash;
    multiplicities.mutable_at(j) = e.multiplicity;
    occurrences.mutable_at(j) = e.occurrence;
    shingles.mutable_at(j) = e.shingle;
    centres[j] = e.centre;
    normals[j] = e.normal;
  }
  py::dict out;
  out["hashes"] = hashes;
  out["multiplicities"] = multiplicities;
  out["occurrences"] = occurrences;
  out["shingles"] = shingles;
  out["centres"] = array_of<float>(centres);
  out["normals"] = array_of<float>(normals);
  return out;
}

}  // namespace

void bind_fingerprint(py::module_& m) {
  py::class_<Fingerprint>(m, "Fingerprint", "A shape's fingerprint: m min-hashes of its shingles.")
      .def_readonly("name", &Fingerprint::name)
      .def_readonly("num_shingles", &Fingerprint::num_shingles)
      .def_readonly("num_distinct", &Fingerprint::num_distinct)
      .def_readonly("area", &Fingerprint::area)
      .def_property_readonly("m", [](const Fingerprint& fp) { return fp.params.m; })
      .def_property_readonly(
          "params",
          [](const Fingerprint& fp) { return from_json(to_json(fp, false)["parameters"]); },
          "the parameters, as in `shapeprint info --json`")
      .def_property_readonly("entries", &entries_of,
                             "numpy arrays of the m min-hash winners: hashes, multiplicities, "
                             "occurrences, shingles (sample index), centres and normals (m x 3)")
      .def(
          "resemblance",
          [](const Fingerprint& a, const Fingerprint& b) {
            return estimate_resemblance(a, b).resemblance;
          },
          py::arg("other"),
          "Estimated resemblance in [0, 1]; ValueError when the parameters differ.")
      .def(
          "save",
          [](const Fingerprint& fp, const std::filesystem::path& path) {
            write_fingerprint(fp, path.string());
          },
          py::arg("path"), "Writes a `.fp` file (atomically).")
      .def(py::pickle(  // as the bytes of its .fp file, e.g. to send it between Dask workers
          [](const Fingerprint& fp) { return py::bytes(encode_fingerprint({fp})); },
          [](const py::bytes& bytes) {
            return decode_fingerprint(std::string(bytes), "a pickled fingerprint").at(0);
          }))
      .def("__repr__", [](const Fingerprint& fp) {
        return "<shapeprint.Fingerprint '" + fp.name + "': m " + std::to_string(fp.params.m) +
               ", " + std::to_string(fp.num_shingles) + " shingles>";
      });
  m.def(
      "fingerprint",
      [](const py::object& what, std::optional<double> delta, std::optional<double> rho, int m,
         std::uint64_t seed, const std::string& preset, bool allow_large) -> py::object {
        const FingerprintRequest r{delta, rho, m, seed, preset, allow_large};
        const bool several = py::isinstance<py::list>(what) || py::isinstance<py::tuple>(what);
        const std::vector<Fingerprint> fps =
            fingerprints_of(several ? py::handle(what) : py::handle(py::make_tuple(what)), r);
        return several ? py::cast(fps) : py::cast(fps[0]);
      },
      py::arg("shapes"), py::arg("delta") = py::none(), py::arg("rho") = py::none(),
      py::arg("m") = 1000, py::arg("seed") = 1, py::arg("preset") = "auto",
      py::arg("allow_large") = false,
      "The fingerprint of a Surface or a file (or a list of them, with shared parameters from "
      "the largest, as the CLI does), with the CLI's defaults: delta 1 % and rho 25 % of the "
      "bounding-box diagonal ('shape'), 1.1 % and 7.5 % for single-view scans ('scan', chosen "
      "by 'auto' when delta and rho are not given), or the 'fragile' preset.");
  m.def(
      "load", [](const std::filesystem::path& path) { return read_fingerprint(path.string()); },
      py::arg("path"), "Reads a single-scale `.fp` file.");
}

}  // namespace shapeprint::python
