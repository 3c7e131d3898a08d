#include "read_ply.h"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>

#include "binary_value.h"
#include "text_lines.h"

namespace shapeprint {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Scalar> scalar_named(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, Scalar>, 16> kNames{{
      {"char", Scalar::Int8},
      {"int8", Scalar::Int8},
      {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},
      {"short", Scalar::Int16},
      {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16},
      {"uint16", Scalar::UInt16},
      {"int", Scalar::Int32},
      {"int32", Scalar::Int32},
      {"uint", Scalar::UInt32},
      {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32},
      {"float32", Scalar::Float32},
      {"double", Scalar::Float64},
      {"float64", Scalar::Float64},
  }};
  for (const auto& [text, scalar] : kNames)
    if (text == name) return scalar;
  return std::nullopt;
}

std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8:
      return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
      return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
      return 4;
    case Scalar::Float64:
      return 8;
  }
  return 0;
}

bool is_integer(Scalar s) { return s != Scalar::Float32 && s != Scalar::Float64; }

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;
  std::optional<Scalar> count_type;  // set for a list
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
};

/// The smallest number of bytes (binary) or characters (ascii: a digit and a blank) that one
/// instance of `e` takes, to refuse counts beyond the file's size before allocating.
std::size_t smallest_instance(const Element& e, Encoding encoding) {
  std::size_t bytes = 0;
  for (const Property& p : e.properties)
    bytes += encoding == Encoding::Ascii ? 2 : size_of(p.count_type ? *p.count_type : p.type);
  return bytes;
}

Header read_header(TextLines& lines, std::uintmax_t file_size) {
  std::vector<std::string_view> t;
  if (!lines.next(t) || t[0] != "ply") lines.fail("expected the 'ply' keyword");
  Header h;
  bool have_format = false;
  while (true) {
    if (!lines.next(t)) lines.fail("the header has no end_header");
    const std::string_view key = t[0];
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (t.size() < 2) lines.fail("expected the format's encoding");
      if (t[1] == "ascii")
        h.encoding = Encoding::Ascii;
      else if (t[1] == "binary_little_endian")
        h.encoding = Encoding::LittleEndian;
      else if (t[1] == "binary_big_endian")
        h.encoding = Encoding::BigEndian;
      else
        lines.fail("unknown encoding '" + std::string(t[1].substr(0, 30)) + "'");
      have_format = true;
    } else if (key == "element") {
      if (t.size() < 3) lines.fail("expected an element's name and count");
      Element e{std::string(t[1]), lines.number<long long>(t[2], "an element count"), {}};
      if (e.count < 0) lines.fail("negative element count");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) lines.fail("a property before any element");
      Property p;
      const bool list = t.size() >= 2 && t[1] == "list";
      if (t.size() < (list ? 5u : 3u)) lines.fail("expected a property's type and name");
      auto type = [&](std::string_view name) {
        const auto s = scalar_named(name);
        if (!s) lines.fail("unknown property type '" + std::string(name.substr(0, 30)) + "'");
        return *s;
      };
      if (list) {
        p.count_type = type(t[2]);
        if (!is_integer(*p.count_type)) lines.fail("a list count must be an integer type");
        p.type = type(t[3]);
        p.name = t[4];
      } else {
        p.type = type(t[1]);
        p.name = t[2];
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      lines.fail("unknown header keyword '" + std::string(key.substr(0, 30)) + "'");
    }
  }
  if (!have_format) lines.fail("the header has no format line");
  for (const Element& e : h.elements) {
    const std::size_t smallest = smallest_instance(e, h.encoding);
    if (smallest > 0 && static_cast<std::uintmax_t>(e.count) > file_size / smallest)
      throw InputError(lines.path(), "element '" + e.name + "' claims " + std::to_string(e.count) +
                                         " instances, more than the file can hold");
  }
  return h;
}

/// Values of the body one at a time, whatever the encoding.
class BodyReader {
 public:
  BodyReader(TextLines& lines, Encoding encoding) : lines_(lines), encoding_(encoding) {}

  double value(Scalar type, const Element& e, long long instance) {
    if (encoding_ == Encoding::Ascii) return ascii_value(type, e, instance);
    std::array<unsigned char, 8> bytes{};
    const std::size_t n = size_of(type);
    if (!lines_.stream().read(reinterpret_cast<char*>(bytes.data()), n)) truncated(e, instance);
    if ((encoding_ == Encoding::BigEndian) == (std::endian::native == std::endian::little))
      std::reverse(bytes.begin(), bytes.begin() + n);
    return decode(type, bytes.data());
  }

 private:
  double ascii_value(Scalar type, const Element& e, long long instance) {
    while (next_ == tokens_.size()) {
      if (!lines_.next(tokens_)) truncated(e, instance);
      next_ = 0;
    }
    const std::string_view token = tokens_[next_++];
    if (is_integer(type)) return static_cast<double>(lines_.number<long long>(token, "an integer"));
    return lines_.number<double>(token, "a number");
  }

  static double decode(Scalar type, const unsigned char* b) {
    switch (type) {
      case Scalar::Int8:
        return binary_value<std::int8_t>(b);
      case Scalar::UInt8:
        return binary_value<std::uint8_t>(b);
      case Scalar::Int16:
        return binary_value<std::int16_t>(b);
      case Scalar::UInt16:
        return binary_value<std::uint16_t>(b);
      case Scalar::Int32:
        return binary_value<std::int32_t>(b);
      case Scalar::UInt32:
        return binary_value<std::uint32_t>(b);
      case Scalar::Float32:
        return binary_value<float>(b);
      case Scalar::Float64:
        return binary_value<double>(b);
    }
    return 0;
  }

  [[noreturn]] void truncated(const Element& e, long long instance) const {
    throw InputError(lines_.path(), "truncated: the file ends in " + e.name + " " +
                                        std::to_string(instance) + " of " +
                                        std::to_string(e.count));
  }

  TextLines& lines_;
  Encoding encoding_;
  std::vector<std::string_view> tokens_;
  std::size_t next_ = 0;
};

int index_of(const Element& e, std::initializer_list<std::string_view> names) {
  for (std::size_t k = 0; k < e.properties.size(); ++k)
    for (std::string_view name : names)
      if (e.properties[k].name == name) return static_cast<int>(k);
  return -1;
}

}  // namespace

void read_ply(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles) {
  TextLines lines(path, '\0');
  std::error_code ec;
  const Header header = read_header(lines, std::filesystem::file_size(path, ec));
  vertices.clear();
  triangles.clear();
  bool have_vertices = false;
  BodyReader body(lines, header.encoding);
  std::vector<int> corners;
  for (const Element& e : header.elements) {
    const bool is_vertex = e.name == "vertex" && !have_vertices;
    const bool is_face = e.name == "face";
    std::array<int, 3> xyz{-1, -1, -1};
    int face_list = -1;
    if (is_vertex) {
      have_vertices = true;
      xyz = {index_of(e, {"x"}), index_of(e, {"y"}), index_of(e, {"z"})};
      for (int k : xyz)
        if (k < 0 || e.properties[k].count_type)
          throw InputError(path, "the vertex element needs scalar x, y and z properties");
      vertices.reserve(e.count);
    }
    if (is_face) {
      face_list = index_of(e, {"vertex_indices", "vertex_index"});
      if (face_list < 0 || !e.properties[face_list].count_type ||
          !is_integer(e.properties[face_list].type))
        throw InputError(path, "the face element needs an integer vertex_indices list");
    }
    for (long long i = 0; i < e.count; ++i) {
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        const Property& p = e.properties[k];
        if (!p.count_type) {
          const double v = body.value(p.type, e, i);
          for (int axis = 0; axis < 3; ++axis)
            if (k == xyz[axis]) point[axis] = v;
          continue;
        }
        const double length = body.value(*p.count_type, e, i);
        // A list cannot hold more values than the file has bytes (or, in text, characters).
        if (length < 0 || length > 1e9)
          throw InputError(path, e.name + " " + std::to_string(i) + " has a list of length " +
                                     std::to_string(static_cast<long long>(length)));
        if (k == face_list) corners.clear();
        for (long long m = 0; m < static_cast<long long>(length); ++m) {
          const double v = body.value(p.type, e, i);
          if (k == face_list) {
            if (!(v >= 0 && v < static_cast<double>(vertices.size())))
              throw InputError(path,
                               "face " + std::to_string(i) + " refers to a vertex out of range");
            corners.push_back(static_cast<int>(v));
          }
        }
      }
      if (is_vertex) vertices.push_back(point);
      if (is_face) {
        if (corners.size() < 3)
          throw InputError(path, "face " + std::to_string(i) + " has fewer than 3 corners");
        for (std::size_t m = 1; m + 1 < corners.size(); ++m)
          triangles.emplace_back(corners[0], corners[m], corners[m + 1]);
      }
    }
  }
  if (!have_vertices) throw InputError(path, "the header declares no vertex element");
}

}  // namespace shapeprint
