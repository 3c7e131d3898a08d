#include "shapeprint/util/atomic_file.h"

#include <unistd.h>

#include <filesystem>

#include "shapeprint/util/error.h"

namespace shapeprint {

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temporary)>& write) {
  namespace fs = std::filesystem;
  const fs::path final_path(path);
  // Hidden, named by the process (two writers never share one), extension kept.
  std::string name = ".";
  name += final_path.filename().string();
  name += ".partial-" + std::to_string(getpid());
  name += final_path.extension().string();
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
