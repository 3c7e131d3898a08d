// A scratch folder per test (GoogleTest only; benchmarks use ScratchDir directly).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

namespace shapeprint::fixtures {

/// The running test's own fresh folder: made on the first call within a test and returned again
/// on later calls in it; every one is removed when the test program exits.
inline std::filesystem::path scratch_dir() {
  static std::map<std::string, ScratchDir> folders;
  const testing::TestInfo* test = testing::UnitTest::GetInstance()->current_test_info();
  const std::string name =
      test ? std::string(test->test_suite_name()) + "-" + test->name() : std::string("setup");
  std::string folder = "shapeprint-" + name;
  std::replace(folder.begin(), folder.end(), '/', '_');  // parameterised tests: Suite/Test/0
  auto it = folders.find(name);
  if (it == folders.end()) it = folders.emplace(name, ScratchDir(folder)).first;
  return it->second.path();
}

/// Expects read_surface to throw an InputError whose message names the file, contains `what`
/// and fits on one line.
inline void expect_input_error(const std::filesystem::path& path, const std::string& what) {
  try {
    read_surface(path.string());
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

}  // namespace shapeprint::fixtures
