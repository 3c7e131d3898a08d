// Benchmarks stop on bad input the way the CLI does: one line naming the problem, status 1.
#pragma once

#include <cstdio>
#include <exception>

namespace shapeprint::bench {

/// Returns `body()`'s status; an exception instead prints "PROGRAM: error: WHAT" and gives 1.
template <class Body>
int report_errors(const char* program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace shapeprint::bench
