// Parallel loops over a batch whose items may fail, with an error that repeats from run to run.
#pragma once

#include <tbb/parallel_for.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <vector>

namespace shapeprint {

/// Runs body(i) for every i < n in parallel. When bodies throw, rethrows the error of the lowest
/// failing i once the loop is done, whatever order the threads ran in, so that a batch with two
/// bad inputs always names the same one; items above the lowest failure seen so far are skipped.
template <typename Body>
void parallel_for_first_error(std::size_t n, const Body& body) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> first_failure{n};
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (i > first_failure.load(std::memory_order_relaxed)) return;
    try {
      body(i);
    } catch (...) {
      errors[i] = std::current_exception();
      std::size_t seen = first_failure.load();
      while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
      }
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace shapeprint
