// Fingerprints: computed from a surface or a file, compared, saved and loaded as `.fp` files; the
// min-hash entries as numpy arrays and the parameters as a dict.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>

#include "arrays.h"
#include "bindings.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/compare_matrix.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"

namespace py = pybind11;

namespace shapeprint::python {
py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void require_list(const py::handle& items, const std::string& call) {
  if (py::isinstance<py::str>(items))
    throw std::invalid_argument(call + " takes a list of items; for one path: " + call +
                                "([path])");
}

std::string path_of(const py::handle& item) {
  if (py::isinstance<py::str>(item) ||
      py::isinstance(item, py::module_::import("os").attr("PathLike")))
    return py::str(py::module_::import("os").attr("fspath")(item));
  throw py::type_error("expected a path (str or os.PathLike) or a shapeprint object, not " +
                       std::string(py::str(py::type::of(item).attr("__name__"))));
}

std::vector<Surface> surfaces_of(const py::handle& items) {
  std::vector<Surface> out;
  for (const py::handle item : items) {
    if (py::isinstance<Surface>(item)) {
      out.push_back(item.cast<const Surface&>());
      continue;
    }
    const std::string path = path_of(item);
    const py::gil_scoped_release release;
    out.push_back(read_surface(path));
  }
  return out;
}

BatchOptions batch_options_of(const FingerprintRequest& r, ParameterRequest request) {
  BatchOptions b;
  b.request = std::move(request);
  b.request.delta = r.delta;
  b.request.rho = r.rho;
  b.request.base.m = r.m;
  b.request.base.seed = r.seed;
  if (r.preset == "fragile")
    b.fragile = true;
  else if (r.preset == "scan")
    b.scans = true;
  else if (r.preset == "shape")
    b.auto_scan_preset = false;
  else if (r.preset != "auto")
    throw std::invalid_argument("preset must be 'auto', 'shape', 'scan' or 'fragile', not '" +
                                r.preset + "'");
  b.limits = r.allow_large ? ResourceLimits::unlimited() : ResourceLimits{};
  return b;
}

std::vector<Fingerprint> fingerprints_of(const std::vector<Surface>& surfaces,
                                         const FingerprintRequest& r, ParameterRequest request) {
  const BatchOptions options = batch_options_of(r, std::move(request));
  // Shared absolute lengths, from the largest shape, as the CLI resolves several inputs.
  const BatchParameters parameters = resolve_batch(surfaces, options);
  const py::gil_scoped_release release;
  std::vector<Fingerprint> out;
  for (auto& scales : fingerprint_surfaces(surfaces, parameters.scales, options.limits, false))
    out.push_back(std::move(scales[0]));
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
            try {
              return estimate_resemblance(a, b).resemblance;
            } catch (const IncompatibleError& e) {
              const auto lengths = parameter_differences(a.params, b.params);
              const bool relative = std::any_of(lengths.begin(), lengths.end(), [](auto& d) {
                return d.starts_with("delta ") || d.starts_with("rho ");
              });
              if (!relative) throw;
              throw IncompatibleError(
                  std::string(e.what()) +
                  " default lengths are relative to each call's largest shape: fingerprint the "
                  "shapes in one call, fingerprint([a, b]), or give delta and rho");
            }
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
        if (several && py::len(what) == 0)
          throw std::invalid_argument("fingerprint takes at least one shape; the list is empty");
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
      "matrix",
      [](const py::iterable& items, const std::string& score, int m) {
        require_list(items, "matrix");
        const MatrixScore how = matrix_score_from_string(score);
        const bool registered = needs_shapes(how);
        std::vector<std::vector<Fingerprint>> fps;
        std::vector<py::handle> shapes;
        for (const py::handle item : items) {
          if (py::isinstance<Fingerprint>(item))
            fps.push_back({item.cast<Fingerprint>()});
          else
            shapes.push_back(item);
        }
        if (!shapes.empty() && !fps.empty())
          throw std::invalid_argument(
              "matrix takes Fingerprints, or Surfaces and files to fingerprint, not both");
        if (registered && shapes.empty())
          throw std::invalid_argument("matrix: score '" + score +
                                      "' needs shapes, not Fingerprints");
        std::vector<Surface> surfaces;
        if (!shapes.empty()) {
          surfaces = surfaces_of(py::cast(shapes));
          FingerprintRequest r;
          r.m = m;
          for (const Fingerprint& fp : fingerprints_of(surfaces, r)) fps.push_back({fp});
        }
        std::vector<std::vector<double>> scores;
        {
          const py::gil_scoped_release release;
          scores = score_matrix(fps, surfaces, how);
        }
        const auto n = static_cast<py::ssize_t>(scores.size());
        py::array_t<double> out({n, n});
        for (py::ssize_t i = 0; i < n; ++i)
          for (py::ssize_t j = 0; j < n; ++j) out.mutable_at(i, j) = scores[i][j];
        return out;
      },
      py::arg("shapes"), py::arg("score") = "resemblance", py::arg("m") = 1000,
      "The pairwise score matrix (n x n numpy array) of Fingerprints, or of Surfaces / files "
      "fingerprinted with shared parameters, as `shapeprint matrix` computes it: score "
      "'resemblance' (estimated), 'verified' (the smaller share of either side's shingle "
      "centres that the best motion their matches propose lays on the other's surface) or, for "
      "shapes, 'registered' (each pair registered as align registers it: the "
      "fitness of a pose that passes every test, else 0; seconds a pair) or 'evidence' (as "
      "slow: the overlap measured in the registered pose when it passes, else the consensus of "
      "`overlap`).");
  m.def(
      "load", [](const std::filesystem::path& path) { return read_fingerprint(path.string()); },
      py::arg("path"), "Reads a single-scale `.fp` file.");
}

}  // namespace shapeprint::python
