#include "read_gltf.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>

#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

/// Geometry only: images are neither decoded nor checked.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

/// Reads one file's model; tinygltf's messages become one line naming the file.
class GltfReader {
 public:
  GltfReader(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
             std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts)
      : path_(path), vertices_(vertices), triangles_(triangles), parts_(parts) {}

  void read() {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    std::string err, warn;
    std::string extension = std::filesystem::path(path_).extension().string();
    for (char& ch : extension) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const bool binary = extension == ".glb";  // as read_surface chose this reader
    bool ok = false;
    try {
      ok = binary ? loader.LoadBinaryFromFile(&model_, &err, &warn, path_)
                  : loader.LoadASCIIFromFile(&model_, &err, &warn, path_);
    } catch (const std::exception& e) {
      fail(e.what());
    }
    if (!ok) fail(err.empty() ? "not a glTF 2.0 file" : err);
    for (const int root : roots()) place(root, Eigen::Matrix4d::Identity(), 0);
    if (triangles_.empty()) fail("no triangles in the scene");
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    // tinygltf ends its messages with a newline and may give several lines: keep the first.
    std::string line = problem.substr(0, problem.find('\n'));
    throw InputError(path_, "glTF: " + line);
  }

  /// The nodes the default scene (else the first) places; with no scene, every node that is no
  /// other's child.
  std::vector<int> roots() const {
    if (!model_.scenes.empty()) {
      const int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (s >= static_cast<int>(model_.scenes.size())) fail("default scene out of range");
      return model_.scenes[s].nodes;
    }
    std::vector<char> child(model_.nodes.size(), 0);
    for (const tinygltf::Node& n : model_.nodes)
      for (const int c : n.children)
        if (c >= 0 && c < static_cast<int>(child.size())) child[c] = 1;
    std::vector<int> out;
    for (std::size_t i = 0; i < child.size(); ++i)
      if (!child[i]) out.push_back(static_cast<int>(i));
    return out;
  }

  static Eigen::Matrix4d local_transform(const tinygltf::Node& n) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (n.matrix.size() == 16) {
      for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = n.matrix[k];  // column-major
      return m;
    }
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    if (n.translation.size() == 3)
      a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4)
      a.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                   .normalized());
    if (n.scale.size() == 3) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
    return a.matrix();
  }

  void place(int node, const Eigen::Matrix4d& parent, int depth) {
    if (node < 0 || node >= static_cast<int>(model_.nodes.size())) fail("node out of range");
    // A tree has no path longer than its nodes; a longer one is a cycle.
    if (depth > static_cast<int>(model_.nodes.size())) fail("the node hierarchy has a cycle");
    // Nodes may be shared: a few dozen levels of shared children would place billions.
    if (++placed_ > kMaxPlacedNodes) fail("the scene places more than 10^6 nodes");
    const tinygltf::Node& n = model_.nodes[node];
    const Eigen::Matrix4d world = parent * local_transform(n);
    if (!world.allFinite()) fail("node " + std::to_string(node) + " has a non-finite transform");
    if (n.mesh >= 0) add_mesh(node, n.mesh, world);
    for (const int c : n.children) place(c, world, depth + 1);
  }

  /// The bytes of `count` elements of `accessor`, each `element` bytes long, checked to lie
  /// inside their buffer; the stride between them in `stride`.
  const unsigned char* elements(const tinygltf::Accessor& accessor, std::size_t element,
                                std::size_t& stride) const {
    if (accessor.sparse.isSparse) fail("sparse accessors are not supported");
    if (accessor.bufferView < 0 ||
        accessor.bufferView >= static_cast<int>(model_.bufferViews.size()))
      fail("an accessor has no buffer view (compressed geometry is not supported)");
    const tinygltf::BufferView& view = model_.bufferViews[accessor.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size()))
      fail("a buffer view's buffer is out of range");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const int byte_stride = accessor.ByteStride(view);
    if (byte_stride <= 0) fail("an accessor has an invalid stride");
    stride = static_cast<std::size_t>(byte_stride);
    const std::uint64_t start = static_cast<std::uint64_t>(view.byteOffset) + accessor.byteOffset;
    const std::uint64_t span =
        accessor.count == 0 ? 0 : (accessor.count - 1) * std::uint64_t{stride} + element;
    if (accessor.byteOffset + span > view.byteLength ||
        view.byteOffset + view.byteLength > data.size())
      fail("an accessor reaches past the end of its buffer");
    return data.data() + start;
  }

  void add_mesh(int node, int mesh, const Eigen::Matrix4d& world) {
    if (mesh >= static_cast<int>(model_.meshes.size())) fail("mesh out of range");
    const tinygltf::Mesh& m = model_.meshes[mesh];
    MeshPart part;
    part.name = !model_.nodes[node].name.empty() ? model_.nodes[node].name
                : !m.name.empty()                ? m.name
                                                 : "node " + std::to_string(node);
    part.first_triangle = triangles_.size();
    for (const tinygltf::Primitive& p : m.primitives) add_primitive(p, world);
    part.triangle_count = triangles_.size() - part.first_triangle;
    if (part.triangle_count > 0) parts_.push_back(part);
  }

  void add_primitive(const tinygltf::Primitive& p, const Eigen::Matrix4d& world) {
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN)
      return;  // points and lines hold no surface
    if (p.extensions.count("KHR_draco_mesh_compression"))
      fail("Draco-compressed meshes are not supported");
    const auto position = p.attributes.find("POSITION");
    if (position == p.attributes.end()) fail("a triangle primitive has no POSITION");
    if (position->second < 0 || position->second >= static_cast<int>(model_.accessors.size()))
      fail("POSITION accessor out of range");
    const tinygltf::Accessor& pa = model_.accessors[position->second];
    if (pa.type != TINYGLTF_TYPE_VEC3 || pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      fail("POSITION must be float VEC3 (quantised positions are not supported)");
    std::size_t stride = 0;
    const unsigned char* bytes = elements(pa, 3 * sizeof(float), stride);
    const std::size_t first = vertices_.size();
    if (first + pa.count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail("more than 2^31 vertices");
    for (std::size_t i = 0; i < pa.count; ++i) {
      float xyz[3];
      std::memcpy(xyz, bytes + i * stride, sizeof xyz);
      vertices_.push_back((world * Eigen::Vector4d(xyz[0], xyz[1], xyz[2], 1.0)).head<3>());
    }
    std::vector<std::uint32_t> indices;
    if (p.indices >= 0) {
      if (p.indices >= static_cast<int>(model_.accessors.size()))
        fail("index accessor out of range");
      const tinygltf::Accessor& ia = model_.accessors[p.indices];
      std::size_t size = 0;
      switch (ia.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          size = 1;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
          size = 2;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
          size = 4;
          break;
        default:
          fail("indices must be unsigned bytes, shorts or ints");
      }
      if (ia.type != TINYGLTF_TYPE_SCALAR) fail("indices must be scalars");
      std::size_t index_stride = 0;
      const unsigned char* ib = elements(ia, size, index_stride);
      for (std::size_t i = 0; i < ia.count; ++i) {
        std::uint32_t v = 0;
        if (size == 1) v = ib[i * index_stride];
        if (size == 2) {
          std::uint16_t s;
          std::memcpy(&s, ib + i * index_stride, 2);
          v = s;
        }
        if (size == 4) std::memcpy(&v, ib + i * index_stride, 4);
        if (v >= pa.count)
          fail("index " + std::to_string(v) + " is outside the primitive's " +
               std::to_string(pa.count) + " vertices");
        indices.push_back(v);
      }
    } else {
      for (std::size_t i = 0; i < pa.count; ++i) indices.push_back(static_cast<std::uint32_t>(i));
    }
    auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      triangles_.push_back(Eigen::Vector3i(static_cast<int>(first + a), static_cast<int>(first + b),
                                           static_cast<int>(first + c)));
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        add(indices[i], indices[i + 1], indices[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t i = 0; i + 2 < indices.size(); ++i)
        i % 2 ? add(indices[i + 1], indices[i], indices[i + 2])
              : add(indices[i], indices[i + 1], indices[i + 2]);
    } else {
      for (std::size_t i = 1; i + 1 < indices.size(); ++i)
        add(indices[0], indices[i], indices[i + 1]);
    }
  }

  const std::string& path_;
  std::vector<Eigen::Vector3d>& vertices_;
  std::vector<Eigen::Vector3i>& triangles_;
  std::vector<MeshPart>& parts_;
  tinygltf::Model model_;
  static constexpr std::size_t kMaxPlacedNodes = 1000000;
  std::size_t placed_ = 0;
};

}  // namespace

void read_gltf(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
               std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts) {
  GltfReader(path, vertices, triangles, parts).read();
}

}  // namespace shapeprint
