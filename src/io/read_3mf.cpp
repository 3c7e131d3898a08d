#include "read_3mf.h"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <exception>
#include <limits>
#include <string>

#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

/// Releases a lib3mf handle when it goes out of scope.
class Handle {
 public:
  Handle() = default;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (handle_) NMR::lib3mf_release(handle_);
  }
  NMR::PLib3MFBase** out() { return &handle_; }
  NMR::PLib3MFBase* get() const { return handle_; }

 private:
  NMR::PLib3MFBase* handle_ = nullptr;
};

/// 3MF's 3 x 4 transform (lib3mf's fields: rows of the matrix acting on column vectors).
Eigen::Matrix4d to_matrix(const NMR::MODELTRANSFORM& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = t.m_fFields[r][c];
  return m;
}

class ThreeMfReader {
 public:
  ThreeMfReader(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
                std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts)
      : path_(path), vertices_(vertices), triangles_(triangles), parts_(parts) {}

  void read() {
    Handle model, reader, items;
    check(NMR::lib3mf_createmodel(model.out()), nullptr, "cannot create a model");
    check(NMR::lib3mf_model_queryreader(model.get(), "3mf", reader.out()), model.get(),
          "no 3MF reader");
    check(NMR::lib3mf_reader_readfromfileutf8(reader.get(), path_.c_str()), reader.get(),
          "not a readable 3MF file");
    check(NMR::lib3mf_model_getbuilditems(model.get(), items.out()), model.get(), "no build");
    for (int k = 0;; ++k) {
      BOOL more = false;
      check(NMR::lib3mf_builditemiterator_movenext(items.get(), &more), items.get(), "build");
      if (!more) break;
      Handle item, object;
      check(NMR::lib3mf_builditemiterator_getcurrent(items.get(), item.out()), items.get(),
            "build item");
      check(NMR::lib3mf_builditem_getobjectresource(item.get(), object.out()), item.get(),
            "a build item's object");
      const Eigen::Matrix4d placed =
          transform_of(item.get(), NMR::lib3mf_builditem_hasobjecttransform,
                       NMR::lib3mf_builditem_getobjecttransform, "a build item's transform");
      MeshPart part;
      part.name = name_of(object.get());
      if (part.name.empty()) part.name = "item " + std::to_string(k + 1);
      part.first_triangle = triangles_.size();
      add_object(object.get(), placed, 0);
      part.triangle_count = triangles_.size() - part.first_triangle;
      if (part.triangle_count > 0) parts_.push_back(part);
    }
    if (triangles_.empty()) fail("no triangles in the build");
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(path_, "3MF: " + problem);
  }

  /// Fails with lib3mf's own message for `handle` (when it has one) unless `result` is success.
  void check(LIB3MFRESULT result, NMR::PLib3MFBase* handle, const char* what) const {
    if (result == LIB3MF_OK) return;
    DWORD code = 0;
    LPCSTR message = nullptr;
    std::string detail;
    if (handle && NMR::lib3mf_getlasterror(handle, &code, &message) == LIB3MF_OK && message)
      detail = message;
    fail(std::string(what) + (detail.empty() ? "" : " (" + detail + ")"));
  }

  /// The transform of a build item or a component (`has` and `get` are lib3mf's for it); the
  /// identity when it has none.
  template <class Has, class Get>
  Eigen::Matrix4d transform_of(NMR::PLib3MFBase* handle, Has has, Get get, const char* what) const {
    BOOL present = false;
    check(has(handle, &present), handle, what);
    if (!present) return Eigen::Matrix4d::Identity();
    NMR::MODELTRANSFORM t;
    check(get(handle, &t), handle, what);
    return to_matrix(t);
  }

  std::string name_of(NMR::PLib3MFBase* object) const {
    ULONG needed = 0;
    if (NMR::lib3mf_object_getnameutf8(object, nullptr, 0, &needed) != LIB3MF_OK || needed == 0)
      return "";
    std::string name(needed + 1, '\0');
    if (NMR::lib3mf_object_getnameutf8(object, name.data(), needed + 1, &needed) != LIB3MF_OK)
      return "";
    name.resize(name.find('\0') == std::string::npos ? name.size() : name.find('\0'));
    return name;
  }

  void add_object(NMR::PLib3MFBase* object, const Eigen::Matrix4d& world, int depth) {
    // 3MF objects refer only to objects defined before them, so no cycle; a deep chain of
    // shared components would still place exponentially many copies.
    constexpr int kMaxDepth = 32;
    constexpr std::size_t kMaxPlacements = 1000000;
    if (depth > kMaxDepth) fail("components nested more than 32 deep");
    if (++placements_ > kMaxPlacements) fail("the build places more than 10^6 objects");
    BOOL is_mesh = false, is_components = false;
    check(NMR::lib3mf_object_ismeshobject(object, &is_mesh), object, "an object");
    check(NMR::lib3mf_object_iscomponentsobject(object, &is_components), object, "an object");
    if (is_mesh) add_mesh(object, world);
    if (!is_components) return;
    DWORD count = 0;
    check(NMR::lib3mf_componentsobject_getcomponentcount(object, &count), object, "components");
    for (DWORD i = 0; i < count; ++i) {
      Handle component, child;
      check(NMR::lib3mf_componentsobject_getcomponent(object, i, component.out()), object,
            "a component");
      check(NMR::lib3mf_component_getobjectresource(component.get(), child.out()), component.get(),
            "a component's object");
      const Eigen::Matrix4d local =
          transform_of(component.get(), NMR::lib3mf_component_hastransform,
                       NMR::lib3mf_component_gettransform, "a component's transform");
      add_object(child.get(), world * local, depth + 1);
    }
  }

  void add_mesh(NMR::PLib3MFBase* mesh, const Eigen::Matrix4d& world) {
    DWORD vertex_count = 0, triangle_count = 0;
    check(NMR::lib3mf_meshobject_getvertexcount(mesh, &vertex_count), mesh, "a mesh");
    check(NMR::lib3mf_meshobject_gettrianglecount(mesh, &triangle_count), mesh, "a mesh");
    const std::size_t first = vertices_.size();
    if (first + vertex_count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail("more than 2^31 vertices");
    std::vector<NMR::MODELMESHVERTEX> v(vertex_count);
    std::vector<NMR::MODELMESHTRIANGLE> t(triangle_count);
    if (vertex_count > 0)
      check(NMR::lib3mf_meshobject_getvertices(mesh, v.data(), vertex_count, nullptr), mesh,
            "a mesh's vertices");
    if (triangle_count > 0)
      check(NMR::lib3mf_meshobject_gettriangleindices(mesh, t.data(), triangle_count, nullptr),
            mesh, "a mesh's triangles");
    for (const NMR::MODELMESHVERTEX& p : v)
      vertices_.push_back(
          (world * Eigen::Vector4d(p.m_fPosition[0], p.m_fPosition[1], p.m_fPosition[2], 1.0))
              .head<3>());
    for (const NMR::MODELMESHTRIANGLE& f : t) {
      for (const DWORD index : f.m_nIndices)
        if (index >= vertex_count)
          fail("triangle index " + std::to_string(index) + " is outside the mesh's " +
               std::to_string(vertex_count) + " vertices");
      triangles_.push_back(Eigen::Vector3i(static_cast<int>(first + f.m_nIndices[0]),
                                           static_cast<int>(first + f.m_nIndices[1]),
                                           static_cast<int>(first + f.m_nIndices[2])));
    }
  }

  const std::string& path_;
  std::vector<Eigen::Vector3d>& vertices_;
  std::vector<Eigen::Vector3i>& triangles_;
  std::vector<MeshPart>& parts_;
  std::size_t placements_ = 0;
};

}  // namespace

void read_3mf(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts) {
  try {
    ThreeMfReader(path, vertices, triangles, parts).read();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("3MF: ") + e.what());
  }
}

}  // namespace shapeprint
