// Open3D prints its own warnings for every file it reads or writes; shapeprint reports problems
// itself (InputError), so the readers and writers turn Open3D's down to errors once.
#pragma once

#include <open3d/utility/Logging.h>

namespace shapeprint {

inline void quiet_open3d() {
  static const bool once = [] {
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
    return true;
  }();
  (void)once;
}

}  // namespace shapeprint
