// Output files that are either complete or absent: written under a temporary name in the same
// folder, then renamed over the final one.
#pragma once

#include <functional>
#include <string>

namespace shapeprint {

/// Calls `write` with a temporary path in `path`'s folder that has the same extension (so writers
/// that pick the format by extension still work), then renames it to `path`. If `write` throws,
/// or the rename fails, the temporary file is removed and `path` keeps what it held before, so an
/// interrupted or failed write never leaves a partial file under the final name. Throws
/// InputError naming `path` when the rename fails; whatever `write` throws passes through.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temporary)>& write);

}  // namespace shapeprint
