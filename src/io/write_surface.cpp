#include "shapeprint/io/write_surface.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include "open3d_quiet.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

void write_surface(const Surface& surface, const std::string& path,
                   const std::vector<Eigen::Vector3d>& vertex_colours) {
  quiet_open3d();
  bool ok;
  if (surface.is_point_cloud()) {
    open3d::geometry::PointCloud cloud;
    cloud.points_ = surface.vertices;
    cloud.normals_ = surface.normals;
    cloud.colors_ = vertex_colours;
    ok = open3d::io::WritePointCloud(path, cloud);
  } else {
    open3d::geometry::TriangleMesh mesh;
    mesh.vertices_ = surface.vertices;
    mesh.triangles_ = surface.triangles;
    mesh.vertex_colors_ = vertex_colours;
    mesh.ComputeTriangleNormals();  // STL stores them
    ok = open3d::io::WriteTriangleMesh(path, mesh);
  }
  if (!ok) throw InputError(path, "cannot write the file");
}

}  // namespace shapeprint
