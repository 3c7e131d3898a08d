// Surfaces: read from a file, or made from numpy arrays (an Open3D or trimesh object converts in
// one line: Surface(np.asarray(mesh.vertices), np.asarray(mesh.triangles))).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "shapeprint/io/read_surface.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

ReadOptions read_options(const std::optional<py::object>& viewpoint) {
  ReadOptions options;
  if (viewpoint && !viewpoint->is_none()) {
    const auto v = py::array_t<double, py::array::forcecast>::ensure(*viewpoint);
    if (!v || v.size() != 3) throw std::invalid_argument("viewpoint must be 3 numbers");
    options.viewpoint = Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
    if (!options.viewpoint->allFinite())
      throw std::invalid_argument("viewpoint must be 3 finite numbers");
  }
  return options;
}

Surface from_arrays(const py::object& vertices, const py::object& faces, const py::object& normals,
                    const std::string& name, const std::optional<py::object>& viewpoint) {
  std::vector<Eigen::Vector3d> points = rows_of<double>(vertices, "vertices");
  if (!faces.is_none()) {
    std::vector<Eigen::Vector3i> triangles =
        faces_of(faces, static_cast<std::int64_t>(points.size()));
    const py::gil_scoped_release release;
    return make_mesh(std::move(points), std::move(triangles), name);
  }
  if (normals.is_none()) {
    const ReadOptions options = read_options(viewpoint);
    const py::gil_scoped_release release;
    return make_cloud(std::move(points), name, options);
  }
  Surface cloud = make_cloud(points, name, read_options(viewpoint));
  std::vector<Eigen::Vector3d> given = rows_of<double>(normals, "normals");
  if (given.size() != cloud.vertices.size())
    throw std::invalid_argument("normals must have one row per vertex");
  for (Eigen::Vector3d& n : given) {
    if (!(n.norm() > 0) || !n.allFinite())
      throw std::invalid_argument("normals must be finite and non-zero");
    n.normalize();
  }
  cloud.normals = std::move(given);
  return cloud;
}

}  // namespace

void bind_geometry(py::module_& m) {
  py::class_<Surface>(m, "Surface",
                      "A triangle mesh, or a point cloud (a range scan) with oriented normals.")
      .def(py::init(&from_arrays), py::arg("vertices"), py::arg("faces") = py::none(),
           py::arg("normals") = py::none(), py::arg("name") = "array",
           py::arg("viewpoint") = py::none(),
           "From numpy arrays: vertices (N x 3 float), faces (M x 3 int; None for a point cloud)"
           " and, for a cloud, normals (N x 3; None: estimated as for a scan file, towards "
           "`viewpoint` when given). Cleaned and validated as a file is; `name` names its "
           "fingerprint.")
      .def_property_readonly("vertices",
                             [](const Surface& s) { return array_of<double>(s.vertices); })
      .def_property_readonly("faces", [](const Surface& s) { return array_of<int>(s.triangles); })
      .def_property_readonly("normals",
                             [](const Surface& s) { return array_of<double>(s.normals); })
      .def_readonly("name", &Surface::name)
      .def_property_readonly("is_point_cloud", &Surface::is_point_cloud)
      .def_readonly("single_view", &Surface::single_view,
                    "a range scan seen from one side (normals face its scanner)")
      .def("__repr__", [](const Surface& s) {
        return "<shapeprint.Surface '" + s.name + "': " + std::to_string(s.vertices.size()) +
               (s.is_point_cloud()
                    ? " points>"
                    : " vertices, " + std::to_string(s.triangles.size()) + " faces>");
      });
  m.def(
      "read",
      [](const std::filesystem::path& path, const std::optional<py::object>& viewpoint) {
        const ReadOptions options = read_options(viewpoint);
        const py::gil_scoped_release release;
        return read_surface(path.string(), options);
      },
      py::arg("path"), py::arg("viewpoint") = py::none(),
      "Reads a mesh (PLY, OBJ, OFF, STL, glTF/GLB, 3MF) or a scan (PLY without faces, PCD, XYZ, "
      "XYZN, PTS).");
  m.def(
      "read_parts",
      [](const std::filesystem::path& path) {
        MeshArrays arrays;
        {
          const py::gil_scoped_release release;
          arrays = read_mesh_arrays(path.string());
        }
        py::list parts;
        for (const MeshPart& p : arrays.parts) {
          py::dict part;
          part["name"] = p.name;
          part["first_triangle"] = p.first_triangle;
          part["triangles"] = p.triangle_count;
          parts.append(part);
        }
        return parts;
      },
      py::arg("path"),
      "The objects of a mesh file that holds several (glTF nodes, 3MF build items), as `info` "
      "lists them: dicts of name, first_triangle and triangles (consecutive in the file's "
      "triangle order); [] for other files.");
}

}  // namespace shapeprint::python
