#include "shapeprint/io/write_surface.h"

#include <Model/COM/NMR_DLLInterfaces.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/io/TriangleMeshIO.h>

#include <filesystem>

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

/// One 3MF mesh object built once (lib3mf; Open3D writes no 3MF). False when lib3mf fails.
bool write_3mf(const Surface& mesh, const std::string& path) {
  std::vector<NMR::MODELMESHVERTEX> vertices(mesh.vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int k = 0; k < 3; ++k)
      vertices[i].m_fPosition[k] = static_cast<float>(mesh.vertices[i][k]);
  std::vector<NMR::MODELMESHTRIANGLE> triangles(mesh.triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      triangles[i].m_nIndices[k] = static_cast<DWORD>(mesh.triangles[i][k]);
  NMR::PLib3MFModel* model = nullptr;
  NMR::PLib3MFModelMeshObject* object = nullptr;
  NMR::PLib3MFModelBuildItem* item = nullptr;
  NMR::PLib3MFModelWriter* writer = nullptr;
  const bool ok = NMR::lib3mf_createmodel(&model) == LIB3MF_OK &&
                  NMR::lib3mf_model_addmeshobject(model, &object) == LIB3MF_OK &&
                  NMR::lib3mf_meshobject_setgeometry(
                      object, vertices.data(), static_cast<DWORD>(vertices.size()),
                      triangles.data(), static_cast<DWORD>(triangles.size())) == LIB3MF_OK &&
                  NMR::lib3mf_model_addbuilditem(model, object, nullptr, &item) == LIB3MF_OK &&
                  NMR::lib3mf_model_querywriter(model, "3mf", &writer) == LIB3MF_OK &&
                  NMR::lib3mf_writer_writetofileutf8(writer, path.c_str()) == LIB3MF_OK;
  for (NMR::PLib3MFBase* handle : {writer, item, object, model})
    if (handle) NMR::lib3mf_release(handle);
  return ok;
}

}  // namespace

void write_surface(const Surface& surface, const std::string& path,
                   const std::vector<Eigen::Vector3d>& vertex_colours) {
  quiet_open3d();
  write_atomically(path, [&](const std::string& temporary) {
    const bool three_mf = std::filesystem::path(path).extension() == ".3mf";
    if (three_mf && surface.is_point_cloud())
      throw InputError(path, "3MF holds meshes, not point clouds");
    if (!(three_mf ? write_3mf(surface, temporary)
                   : write_with_open3d(surface, temporary, vertex_colours)))
      throw InputError(path, "cannot write the file");
  });
}

}  // namespace shapeprint
