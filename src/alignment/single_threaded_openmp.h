// Open3D's parallel loops merge per-thread partial sums in timing order and its RANSAC draws
// from one generator shared by the threads: one thread makes a registration repeat exactly.
#pragma once

#include <omp.h>

namespace shapeprint {

/// Runs Open3D's OpenMP loops of the calling thread on one thread while it lives.
class SingleThreadedOpenMP {
 public:
  SingleThreadedOpenMP() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThreadedOpenMP() { omp_set_num_threads(previous_); }
  SingleThreadedOpenMP(const SingleThreadedOpenMP&) = delete;
  SingleThreadedOpenMP& operator=(const SingleThreadedOpenMP&) = delete;

 private:
  int previous_;
};

}  // namespace shapeprint
