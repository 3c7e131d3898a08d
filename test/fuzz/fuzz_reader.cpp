// One libFuzzer harness per reader, as shapeprint calls it: the bytes become a file of the
// reader's format (SHAPEPRINT_FUZZ_FORMAT: fp, off, ply, obj, stl, gltf, glb, 3mf, xyz, pcd, conf,
// labels) and the reader must either return or throw InputError. Any other exception, a crash, a
// hang or a leak is a finding (docs/reliability.md). Built with libFuzzer by scripts/run-fuzz.sh;
// in the normal build replay_main.cpp runs the committed corpus through it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/io/read_scan_poses.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"

namespace {

const std::string kFormat = SHAPEPRINT_FUZZ_FORMAT;

/// A private file of the format's extension, on a memory file system when there is one.
const std::string& input_path() {
  static const std::string path = [] {
    const std::filesystem::path base =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    return (base / ("shapeprint-fuzz-" + std::to_string(getpid()) + "." + kFormat)).string();
  }();
  return path;
}

void read_as_format(const std::string& bytes) {
  if (kFormat == "fp") {
    shapeprint::decode_fingerprint(bytes, "fuzz input");
    return;
  }
  const std::string& path = input_path();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  if (kFormat == "conf") {
    shapeprint::read_scan_poses(path);
  } else if (kFormat == "labels") {
    shapeprint::read_labels(path);
  } else {
    shapeprint::read_surface(path);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    read_as_format(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const shapeprint::InputError&) {
    // The documented answer to bad input.
  }
  return 0;
}
