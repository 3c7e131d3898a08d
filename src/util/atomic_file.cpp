#include "shapeprint/util/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {
// NAME_MAX of Linux's file systems (ext4, xfs, btrfs, tmpfs): bytes in one path component.
constexpr std::size_t kMaxNameBytes = 255;
}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temporary)>& write) {
  namespace fs = std::filesystem;
  const fs::path final_path(path);
  // Hidden, named by the process (two writers never share one), extension kept.
  std::string suffix = ".partial-";
  suffix += std::to_string(getpid());
  suffix += final_path.extension().string();
  std::string name = final_path.filename().string();
  if (name.size() + 1 + suffix.size() > kMaxNameBytes) {
    // A long file name would push the temporary one past the file system's limit: cut it (at a
    // UTF-8 character boundary) and tell names that share the cut apart by a hash of the whole.
    char hash[20];
    std::snprintf(
        hash, sizeof hash, ".%016llx",
        static_cast<unsigned long long>(std::hash<std::string>{}(final_path.filename().string())));
    std::size_t cut = kMaxNameBytes - 1 - std::strlen(hash) - suffix.size();
    while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
    name.resize(cut);
    name += hash;
  }
  name.insert(name.begin(), '.');
  name += suffix;
  const fs::path temporary = final_path.parent_path() / name;
  std::error_code ignored;
  try {
    write(temporary.string());
  } catch (...) {
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(temporary, final_path, ec);
  if (ec) {
    fs::remove(temporary, ignored);
    throw InputError(path, "cannot write the file: " + ec.message());
  }
}

}  // namespace shapeprint
