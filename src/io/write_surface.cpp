#include "shapeprint/io/write_surface.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include "open3d_quiet.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

bool write_with_open3d(const Surface& surface, const std::string& path,
                       const std::vector<Eigen::Vector3d>& vertex_colours) {
  if (surface.is_point_cloud()) {
    open3d::geometry::PointCloud cloud;
    cloud.points_ = surface.vertices;
    cloud.normals_ = surface.normals;
    cloud.colors_ = vertex_colours;
    return open3d::io::WritePointCloud(path, cloud);
  }
  open3d::geometry::TriangleMesh mesh;
  mesh.vertices_ = surface.vertices;
  mesh.triangles_ = surface.triangles;
  mesh.vertex_colors_ = vertex_colours;
  mesh.ComputeTriangleNormals();  // STL stores them
  return open3d::io::WriteTriangleMesh(path, mesh);
}

}  // namespace

void write_surface(const Surface& surface, const std::string& path,
                   const std::vector<Eigen::Vector3d>& vertex_colours) {
  quiet_open3d();
  write_atomically(path, [&](const std::string& temporary) {
    if (!write_with_open3d(surface, temporary, vertex_colours))
      throw InputError(path, "cannot write the file");
  });
}

}  // namespace shapeprint
