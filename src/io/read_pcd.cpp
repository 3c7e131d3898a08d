#include "read_pcd.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>

#include "binary_value.h"
#include "text_lines.h"

namespace shapeprint {
namespace {

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // bytes into a point's record
};

double decode(const Field& f, const unsigned char* b) {
  switch (f.type) {
    case 'F':
      return f.size == 4 ? binary_value<float>(b) : binary_value<double>(b);
    case 'I':
      return f.size == 1   ? binary_value<std::int8_t>(b)
             : f.size == 2 ? binary_value<std::int16_t>(b)
             : f.size == 4 ? binary_value<std::int32_t>(b)
                           : binary_value<std::int64_t>(b);
    default:
      return f.size == 1   ? binary_value<std::uint8_t>(b)
             : f.size == 2 ? binary_value<std::uint16_t>(b)
             : f.size == 4 ? binary_value<std::uint32_t>(b)
                           : binary_value<std::uint64_t>(b);
  }
}

bool valid_size(char type, std::size_t size) {
  return type == 'F' ? size == 4 || size == 8 : size == 1 || size == 2 || size == 4 || size == 8;
}

/// LZF (the compression of DATA binary_compressed): runs of literal bytes and back references.
/// Returns false for a stream that does not decode to exactly `out.size()` bytes.
bool lzf_decompress(const unsigned char* in, std::size_t in_size, std::vector<unsigned char>& out) {
  std::size_t i = 0, o = 0;
  while (i < in_size) {
    const unsigned control = in[i++];
    if (control < 32) {  // control + 1 literal bytes
      const std::size_t n = control + 1;
      if (i + n > in_size || o + n > out.size()) return false;
      std::memcpy(out.data() + o, in + i, n);
      i += n, o += n;
      continue;
    }
    std::size_t length = control >> 5;  // a reference: length + 2 bytes from `distance` back
    if (length == 7) {
      if (i >= in_size) return false;
      length += in[i++];
    }
    if (i >= in_size) return false;
    const std::size_t distance = ((control & 0x1f) << 8) + in[i++] + 1;
    length += 2;
    if (distance > o || o + length > out.size()) return false;
    for (std::size_t k = 0; k < length; ++k, ++o) out[o] = out[o - distance];
  }
  return o == out.size();
}

}  // namespace

PcdCloud read_pcd(const std::string& path) {
  TextLines lines(path, '#');
  std::vector<std::string_view> t;
  std::vector<Field> fields;
  long long width = -1, height = 1, points = -1;
  std::string data;
  PcdCloud cloud;
  auto need_values = [&](std::size_t n) {
    if (t.size() < n + 1)
      lines.fail(std::string(t[0]) + " needs " + std::to_string(n) + " value(s)");
  };
  auto per_field = [&](auto assign) {
    if (fields.empty()) lines.fail(std::string(t[0]) + " before FIELDS");
    need_values(fields.size());
    for (std::size_t k = 0; k < fields.size(); ++k) assign(fields[k], t[k + 1]);
  };
  while (data.empty()) {
    if (!lines.next(t)) lines.fail("the header ends without a DATA line");
    const std::string_view key = t[0];
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      need_values(1);
      fields.clear();
      for (std::size_t k = 1; k < t.size(); ++k) fields.push_back(Field{std::string(t[k])});
    } else if (key == "SIZE") {
      per_field([&](Field& f, std::string_view v) {
        f.size = lines.number<std::size_t>(v, "a field size");
      });
    } else if (key == "TYPE") {
      per_field([&](Field& f, std::string_view v) {
        if (v.size() != 1 || (v[0] != 'F' && v[0] != 'I' && v[0] != 'U'))
          lines.fail("a field type is F, I or U");
        f.type = v[0];
      });
    } else if (key == "COUNT") {
      per_field([&](Field& f, std::string_view v) {
        f.count = lines.number<std::size_t>(v, "a field count");
        if (f.count == 0 || f.count > 1 << 20) lines.fail("a field count must lie in 1..2^20");
      });
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      need_values(1);
      const auto n = lines.number<long long>(t[1], "a point count");
      if (n < 0 || n > (1LL << 31)) lines.fail(std::string(key) + " out of range");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = n;
    } else if (key == "VIEWPOINT") {
      need_values(7);
      cloud.viewpoint = Eigen::Vector3d(lines.number<double>(t[1], "a number"),
                                        lines.number<double>(t[2], "a number"),
                                        lines.number<double>(t[3], "a number"));
    } else if (key == "DATA") {
      need_values(1);
      data = t[1];
      if (data != "ascii" && data != "binary" && data != "binary_compressed")
        lines.fail("unknown DATA encoding '" + data.substr(0, 30) + "'");
    } else {
      lines.fail("unknown header keyword '" + std::string(key.substr(0, 30)) + "'");
    }
  }
  if (fields.empty()) lines.fail("the header has no FIELDS line");
  if (width < 0) lines.fail("the header has no WIDTH line");
  if (points < 0) points = width * height;
  if (width * height != points)
    lines.fail("WIDTH x HEIGHT (" + std::to_string(width * height) + ") differs from POINTS (" +
               std::to_string(points) + ")");
  std::size_t record = 0;
  int xyz[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < fields.size(); ++k) {
    Field& f = fields[k];
    if (!valid_size(f.type, f.size))
      lines.fail("field '" + f.name + "' has type " + f.type + " of size " +
                 std::to_string(f.size));
    f.offset = record;
    record += f.size * f.count;
    for (int axis = 0; axis < 3; ++axis)
      if (f.name == std::string(1, static_cast<char>('x' + axis))) xyz[axis] = static_cast<int>(k);
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) lines.fail("the fields lack x, y or z");
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  std::size_t values = 0;
  for (const Field& f : fields) values += f.count;
  // A point takes `record` bytes in binary, a character and a blank per value in text; LZF
  // expands at most 264 bytes from 3.
  const std::uintmax_t room = data == "ascii"    ? file_size / (2 * values)
                              : data == "binary" ? file_size / record
                                                 : 88 * (file_size / record + 1);
  if (static_cast<std::uintmax_t>(points) > room)
    lines.fail("POINTS (" + std::to_string(points) + ") is more than the file can hold");

  cloud.points.reserve(points);
  if (data == "ascii") {
    for (long long i = 0; i < points; ++i) {
      if (!lines.next(t))
        throw InputError(path, "truncated: the file ends after " + std::to_string(i) + " of " +
                                   std::to_string(points) + " points");
      if (t.size() < values)
        lines.fail("a point needs " + std::to_string(values) + " values, found " +
                   std::to_string(t.size()));
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) {
        std::size_t at = 0;
        for (int k = 0; k < xyz[axis]; ++k) at += fields[k].count;
        p[axis] = lines.number<double>(t[at], "a number");
      }
      cloud.points.push_back(p);
    }
    return cloud;
  }
  const std::vector<unsigned char> body{std::istreambuf_iterator<char>(lines.stream()), {}};
  std::vector<unsigned char> columns;  // binary_compressed: each field's values for every point
  const unsigned char* bytes = body.data();
  if (data == "binary") {
    if (body.size() < record * static_cast<std::size_t>(points))
      throw InputError(path, "truncated: " + std::to_string(body.size()) + " bytes of data for " +
                                 std::to_string(points) + " points of " + std::to_string(record) +
                                 " bytes");
  } else {
    std::uint32_t sizes[2];
    if (body.size() < sizeof sizes) throw InputError(path, "truncated: no compressed sizes");
    std::memcpy(sizes, body.data(), sizeof sizes);
    if (sizes[0] > body.size() - sizeof sizes ||
        sizes[1] != record * static_cast<std::size_t>(points))
      throw InputError(path, "the compressed sizes (" + std::to_string(sizes[0]) + ", " +
                                 std::to_string(sizes[1]) + ") disagree with the file and header");
    columns.resize(sizes[1]);
    if (!lzf_decompress(body.data() + sizeof sizes, sizes[0], columns))
      throw InputError(path, "the compressed data is corrupt");
    bytes = columns.data();
  }
  for (long long i = 0; i < points; ++i) {
    Eigen::Vector3d p;
    for (int axis = 0; axis < 3; ++axis) {
      const Field& f = fields[xyz[axis]];
      const std::size_t at =
          data == "binary" ? i * record + f.offset : f.offset * points + i * f.size * f.count;
      p[axis] = decode(f, bytes + at);
    }
    cloud.points.push_back(p);
  }
  return cloud;
}

}  // namespace shapeprint
