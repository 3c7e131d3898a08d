#include "remeshed.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

namespace shapeprint::bench {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

Surface remeshed(const Surface& mesh, double edge_length) {
  std::vector<Kernel::Point_3> points;
  for (const Eigen::Vector3d& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> faces;
  for (const Eigen::Vector3i& t : mesh.triangles)
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                     static_cast<std::size_t>(t[2])});
  PMP::repair_polygon_soup(points, faces);
  PMP::orient_polygon_soup(points, faces);
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(points, faces, m);
  PMP::isotropic_remeshing(CGAL::faces(m), edge_length, m,
                           CGAL::parameters::number_of_iterations(3));
  m.collect_garbage();
  Surface out;
  out.name = mesh.name;
  for (const Mesh::Vertex_index v : m.vertices()) {
    const Kernel::Point_3& p = m.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const Mesh::Face_index f : m.faces()) {
    Eigen::Vector3i t;
    int c = 0;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      t[c++] = static_cast<int>(v.idx());
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace shapeprint::bench
