// Copies, variants and parts in a collection: the workflow of `shapeprint duplicates`
// (include/shapeprint/applications/find_duplicates.h), answering with what its --json prints.
#include <pybind11/stl.h>

#include "bindings.h"
#include "shapeprint/applications/find_duplicates.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

py::object duplicates(const py::handle& shapes, double min_resemblance, double copy_resemblance,
                      double min_containment, double part_size_ratio, bool surface_check,
                      double min_surface_share, bool parts, bool pieces, int m,
                      std::uint64_t seed) {
  require_list(shapes, "duplicates");
  // Each input named as given: a path as written, a Surface by its name.
  std::vector<std::string> names, paths;
  for (const py::handle& item : shapes) {
    names.push_back(py::isinstance<Surface>(item) ? item.cast<const Surface&>().name
                                                  : path_of(item));
    if (!py::isinstance<Surface>(item)) paths.push_back(names.back());
  }
  require_shape_paths(paths);
  const std::vector<Surface> surfaces = surfaces_of(shapes);
  DuplicateOptions options;
  options.min_resemblance = min_resemblance;
  options.copy_resemblance = copy_resemblance;
  options.min_containment = min_containment;
  options.part_size_ratio = part_size_ratio;
  options.surface_check = surface_check;
  options.min_surface_share = min_surface_share;
  options.parts = parts;
  options.pieces = pieces;
  options.m = m;
  options.seed = seed;
  Duplicates found;
  {
    const py::gil_scoped_release release;
    found = find_duplicates(surfaces, names, options);
  }
  return from_json(to_json(found));
}

}  // namespace

void bind_duplicates(py::module_& m) {
  const DuplicateOptions defaults;
  m.def("duplicates", &duplicates, py::arg("shapes"),
        py::arg("min_resemblance") = defaults.min_resemblance,
        py::arg("copy_resemblance") = defaults.copy_resemblance,
        py::arg("min_containment") = defaults.min_containment,
        py::arg("part_size_ratio") = defaults.part_size_ratio,
        py::arg("surface_check") = defaults.surface_check,
        py::arg("min_surface_share") = defaults.min_surface_share,
        py::arg("parts") = defaults.parts, py::arg("pieces") = defaults.pieces,
        py::arg("m") = defaults.m, py::arg("seed") = defaults.seed,
        "Every copy, variant and part among shapes (Surfaces or paths), as `shapeprint "
        "duplicates --json` finds them: {'files', 'candidate_pairs', 'groups': [{'members'}], "
        "'pairs': [{'a', 'b', 'resemblance', 'verified', 'surface_share' (or None), "
        "'containment', 'verified_containment', "
        "'size_ratio', "
        "'relation' ('copy', 'variant' or "
        "'part', a part first), 'piece' (the piece of b that a matches, 1 = the largest, or None), "
        "'mirrored', 'transform' (a's coordinates onto b's, 4 x 4 rows, "
        "or None)}]}.");
}

}  // namespace shapeprint::python
