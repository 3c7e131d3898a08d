// A property of the command line: any argument list, however wrong, ends with exit 0 or with a
// one-line error (and the status of its kind), never a crash, a hang or a raw exception text.
// The lists are drawn, seeded, from the subcommands, their options and values of every kind
// (numbers out of range, NaN, negative counts, words, missing files, folders, real files).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "scratch.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

/// The last line of `text` (without its newline).
std::string last_line(const std::string& text) {
  std::string s = text;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const std::size_t start = s.rfind('\n');
  return start == std::string::npos ? s : s.substr(start + 1);
}

}  // namespace

TEST(CliArguments, AnyArgumentListEndsCleanlyOrWithOneLineError) {
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res4.ply");
  const fs::path dir = shapeprint::fixtures::scratch_dir();
  fs::copy_file(mesh, dir / "a.ply");
  fs::copy_file(mesh, dir / "b.ply");
  ASSERT_EQ(shapeprint::fixtures::run_cli(
                SHAPEPRINT_CLI,
                "fingerprint -q --m 50 " + (dir / "a.ply").string() + " -o " + dir.string())
                .status,
            0);
  ASSERT_EQ(shapeprint::fixtures::run_cli(SHAPEPRINT_CLI, "fingerprint -q --fragile --m 50 " +
                                                              (dir / "b.ply").string() + " -o " +
                                                              dir.string())
                .status,
            0);
  fs::create_directories(dir / "folder.ply");
  const std::vector<std::string> commands = {
      "fingerprint", "compare", "exact",   "matrix", "info",     "verify",  "db init", "db add",
      "db query",    "db list", "db info", "embed",  "evaluate", "overlap", "align",   "fragments"};
  const std::vector<std::string> options = {
      "--delta",   "--rho",   "--m",           "--seed",       "--jobs",      "-o",
      "--json",    "--top",   "--min",         "--voxel",      "--viewpoint", "--alpha-bins",
      "--fragile", "--scans", "--normalize",   "--threshold",  "--score",     "--max-registrations",
      "-q",        "--help",  "--min-fitness", "--keep-going", "--labels",    "--sampler"};
  const std::vector<std::string> values = {
      "0",           "-1",   "1e308", "nan",      "inf",   "-0.5", "0.5",         "3",
      "99999999999", "abc",  "''",    "a.ply",    "b.ply", "a.fp", "b.fp",        "missing.ply",
      "folder.ply",  "x.db", "none",  "diagonal", "1,2",   "--",   "\xc3\xa9.ply"};
  std::mt19937_64 rng(20261222);
  auto pick = [&](const std::vector<std::string>& from) {
    return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
  };
  for (int trial = 0; trial < 120; ++trial) {
    std::string args = pick(commands);
    const int tokens = std::uniform_int_distribution<int>(0, 6)(rng);
    for (int t = 0; t < tokens; ++t) {
      args += ' ';
      args += std::uniform_int_distribution<int>(0, 2)(rng) == 0 ? pick(options) : pick(values);
    }
    // Run in the scratch folder (relative names resolve there), killed after 120 s: a hang
    // shows as status 137.
    const shapeprint::fixtures::CliRun r = shapeprint::fixtures::run_cli(
        "cd " + dir.string() + " && timeout -s KILL 120 " + std::string(SHAPEPRINT_CLI), args);
    SCOPED_TRACE("shapeprint " + args);
    EXPECT_TRUE(r.status <= 8 || (r.status >= 100 && r.status < 128)) << r.status << r.err;
    if (r.status == 0) continue;
    const std::string line = last_line(r.err);
    EXPECT_EQ(line.rfind("shapeprint: error: ", 0), 0u) << r.err;
    for (const char* raw :
         {"terminate called", "what():", "basic_", "filesystem error", "std::", "Aborted"})
      EXPECT_EQ(r.err.find(raw), std::string::npos) << r.err;
  }
}
