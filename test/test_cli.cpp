// The command-line contract: subcommands, JSON keys, CSV layout, exit codes and error lines.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "scratch.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/format.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

using shapeprint::fixtures::CliRun;

CliRun run(const std::string& args) { return shapeprint::fixtures::run_cli(SHAPEPRINT_CLI, args); }

fs::path scratch() { return shapeprint::fixtures::scratch_dir(); }

}  // namespace

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"fingerprint", "compare", "exact", "matrix", "info", "verify", "db",
                          "db init", "db add", "db query", "db list", "db info", "db remove",
                          "embed", "evaluate", "overlap", "align", "fragments"}) {
    CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
}

TEST(Cli, FingerprintCompareInfoMatrixOnRealMeshes) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/fourleg_386.off");
  SHAPEPRINT_REQUIRE_DATA(c, "retrieval/shrec07_watertight/cup_033.off");
  const fs::path dir = scratch();
  CliRun fp =
      run("fingerprint " + a + " " + b + " " + c + " -o " + dir.string() + " --m 200 --json");
  ASSERT_EQ(fp.status, 0) << fp.err;
  auto written = nlohmann::json::parse(fp.out);
  ASSERT_EQ(written.size(), 3u);
  for (const char* name : {"fourleg_398.fp", "fourleg_386.fp", "cup_033.fp"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;

  const std::string fa = (dir / "fourleg_398.fp").string(), fb = (dir / "fourleg_386.fp").string();
  CliRun cmp = run("compare " + fa + " " + fa + " --json");
  ASSERT_EQ(cmp.status, 0) << cmp.err;
  auto j = nlohmann::json::parse(cmp.out);
  EXPECT_DOUBLE_EQ(j["resemblance"].get<double>(), 1.0);
  EXPECT_EQ(j["matches"], 200);
  EXPECT_EQ(j["m"], 200);

  CliRun info = run("info " + fa + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["parameters"]["m"], 200);
  CliRun text = run("info " + fa);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(
      text.out.find("algorithm       " + std::to_string(shapeprint::kAlgorithmVersion) + "\n"),
      std::string::npos)
      << text.out;

  const fs::path csv = dir / "matrix.csv", png = dir / "matrix.png";
  CliRun matrix = run("matrix " + fa + " " + fb + " " + (dir / "cup_033.fp").string() + " --csv " +
                      csv.string() + " --png " + png.string());
  ASSERT_EQ(matrix.status, 0) << matrix.err;
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, ",fourleg_398,fourleg_386,cup_033");
  std::getline(in, row);
  EXPECT_EQ(row.rfind("fourleg_398,1,", 0), 0u) << row;
  EXPECT_GT(fs::file_size(png), 1000u);
}

TEST(Cli, CompareMatrixAndExactAgreeWithTheLibraryOnTwoShapes) {
  using namespace shapeprint;
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/teddy_162.off");
  const fs::path dir = scratch();
  ASSERT_EQ(run("fingerprint " + a + " " + b + " -o " + dir.string() + " -q").status, 0);
  const std::string fa = (dir / "fourleg_398.fp").string(), fb = (dir / "teddy_162.fp").string();
  const Fingerprint from_a = read_fingerprint(fa), from_b = read_fingerprint(fb);

  // The files hold what the library computes from the same surfaces and the shared parameters,
  // which are the library's defaults for the pair.
  const Surface sa = read_surface(a), sb = read_surface(b);
  const std::vector<Surface> both = {sa, sb};
  EXPECT_EQ(from_a.params, resolve_parameters(ParameterRequest{}, reference_diagonal(both)));
  const Fingerprint direct = fingerprint_surface(sa, from_a.params);
  ASSERT_EQ(direct.entries.size(), from_a.entries.size());
  for (std::size_t j = 0; j < direct.entries.size(); ++j)
    EXPECT_EQ(direct.entries[j].hash, from_a.entries[j].hash) << "component " << j;

  const ResemblanceEstimate expected = estimate_resemblance(from_a, from_b);
  ASSERT_GT(expected.matches, 0);  // two different shapes that share a few signatures
  ASSERT_LT(expected.matches, expected.m);
  CliRun cmp = run("compare " + fa + " " + fb + " --json");
  ASSERT_EQ(cmp.status, 0) << cmp.err;
  const auto j = nlohmann::json::parse(cmp.out);
  EXPECT_EQ(j["matches"], expected.matches);
  EXPECT_DOUBLE_EQ(j["resemblance"].get<double>(), expected.resemblance);

  const fs::path csv = dir / "matrix.csv";
  ASSERT_EQ(run("matrix " + fa + " " + fb + " --csv " + csv.string()).status, 0);
  std::ifstream in(csv);
  std::string header, first, second;
  std::getline(in, header), std::getline(in, first), std::getline(in, second);
  EXPECT_EQ(header, ",fourleg_398,teddy_162");
  const double off_diagonal = std::stod(first.substr(first.rfind(',') + 1));
  EXPECT_NEAR(off_diagonal, expected.resemblance, 1e-6) << first;
  EXPECT_EQ(second.rfind("teddy_162," + first.substr(first.rfind(',') + 1) + ",1", 0), 0u)
      << second;
  // The table on stdout, as printf would lay it out.
  CliRun table = run("matrix " + fa + " " + fb);
  ASSERT_EQ(table.status, 0) << table.err;
  char expected_row[96];
  std::snprintf(expected_row, sizeof expected_row, "\n%-16.16s %8.3f %8.3f\n", "fourleg_398", 1.0,
                expected.resemblance);
  EXPECT_NE(table.out.find(expected_row), std::string::npos) << table.out;

  CliRun exact = run("exact " + a + " " + b + " --json");
  ASSERT_EQ(exact.status, 0) << exact.err;
  const double truth = exact_resemblance(compute_signatures(sa, from_a.params).signatures,
                                         compute_signatures(sb, from_a.params).signatures);
  EXPECT_GT(truth, 0.0);
  EXPECT_NEAR(nlohmann::json::parse(exact.out)["resemblance"].get<double>(), truth, 1e-12);
}

TEST(Cli, SameParametersInAnyPoseFromAnyCommandAndAnyJobCount) {
  using namespace shapeprint;
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/teddy_162.off");
  const fs::path dir = scratch();
  const std::string moved = (dir / "teddy_moved.ply").string();
  write_surface(
      fixtures::shuffled(
          transformed(read_surface(a), fixtures::random_rigid_motion(3, 50.0).matrix()), 4),
      moved);
  auto header = [&](const std::string& mesh, const std::string& flags) {
    const fs::path out = dir / ("out" + std::to_string(std::hash<std::string>()(mesh + flags)));
    const CliRun r = run("fingerprint " + mesh + " -q --m 100 -o " + out.string() + flags);
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string fp = (out / (fs::path(mesh).stem().string() + ".fp")).string();
    return std::make_pair(nlohmann::json::parse(run("info " + fp + " --json").out)["parameters"],
                          fp);
  };
  const auto [original, original_fp] = header(a, " -j 1");
  const auto [posed, posed_fp] = header(moved, " -j 1");
  EXPECT_EQ(original, posed);  // delta and rho from the rotation-invariant diagonal
  // Threads change the order work is done in, never the result.
  const auto [threaded, threaded_fp] = header(a, " -j 2");
  EXPECT_EQ(original, threaded);
  std::ifstream one(original_fp, std::ios::binary), two(threaded_fp, std::ios::binary);
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(one), std::istreambuf_iterator<char>(),
                         std::istreambuf_iterator<char>(two), std::istreambuf_iterator<char>()));
  // exact resolves the same parameters for the same shape (m aside, which it does not use).
  CliRun exact = run("exact " + a + " " + moved + " --json -q");
  ASSERT_EQ(exact.status, 0) << exact.err;
  nlohmann::json from_exact = nlohmann::json::parse(exact.out)["parameters"];
  from_exact["m"] = 100;
  EXPECT_EQ(from_exact, original);
}

TEST(Cli, VerifyTellsTheOriginalFromAnEditedCopy) {
  using namespace shapeprint;
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res2.ply");
  const fs::path dir = scratch();
  ASSERT_EQ(run("fingerprint " + mesh + " --fragile -q -o " + dir.string()).status, 0);
  const std::string fp = (dir / "bun_zipper_res2.fp").string();
  const Surface original = read_surface(mesh);
  const std::string edited = (dir / "edited.ply").string();
  write_surface(
      fixtures::displaced_region(original, 1000, 0.10, 0.02 * bounding_box_diagonal(original)),
      edited);
  CliRun same = run("verify " + fp + " " + mesh + " --json");
  ASSERT_EQ(same.status, 0) << same.err;
  const auto s = nlohmann::json::parse(same.out);
  EXPECT_DOUBLE_EQ(s["resemblance"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["changed_vertices"].get<double>(), 0.0);
  CliRun changed = run("verify " + fp + " " + edited + " --json");
  ASSERT_EQ(changed.status, 0) << changed.err;
  const auto e = nlohmann::json::parse(changed.out);
  EXPECT_LT(e["resemblance"].get<double>(), 0.95);
  EXPECT_GT(e["changed_vertices"].get<double>(), 0.02);
  EXPECT_GT(e["unchanged_vertices"].get<double>(), 0.5);
}

TEST(Cli, MultiScaleCompareIsTheMeanOfItsScales) {
  using namespace shapeprint;
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/fourleg_386.off");
  const fs::path dir = scratch();
  ASSERT_EQ(
      run("fingerprint " + a + " " + b + " --rho 0.15 --rho 0.3 --m 200 -q -o " + dir.string())
          .status,
      0);
  const std::string fa = (dir / "fourleg_398.fp").string(), fb = (dir / "fourleg_386.fp").string();
  const std::vector<Fingerprint> sa = read_fingerprint_scales(fa), sb = read_fingerprint_scales(fb);
  ASSERT_EQ(sa.size(), 2u);
  EXPECT_EQ(sa[0].params.shingles.rho, 0.15);
  EXPECT_EQ(sa[1].params.shingles.rho, 0.3);
  EXPECT_NE(sa[0].entries[0].hash, sa[1].entries[0].hash);  // two scales, not one copied
  const MultiScaleEstimate expected = estimate_resemblance(sa, sb);
  EXPECT_DOUBLE_EQ(expected.combined,
                   (expected.scales[0].resemblance + expected.scales[1].resemblance) / 2);
  CliRun cmp = run("compare " + fa + " " + fb + " --json");
  ASSERT_EQ(cmp.status, 0) << cmp.err;
  const auto j = nlohmann::json::parse(cmp.out);
  EXPECT_DOUBLE_EQ(j["resemblance"].get<double>(), expected.combined) << j.dump();
  EXPECT_EQ(j["matches"], expected.matches) << j.dump();
}

TEST(Cli, ExactGivesResemblanceJson) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  CliRun r = run("exact " + a + " " + a + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["resemblance"].get<double>(), 1.0);
}

TEST(Cli, ErrorsAreOneLineAndNonZero) {
  const fs::path dir = scratch();
  CliRun missing = run("fingerprint /nonexistent/mesh.ply");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("/nonexistent/mesh.ply: no such file"), std::string::npos)
      << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;

  // Lengths in messages keep their significant digits, however small.
  SHAPEPRINT_REQUIRE_DATA(mesh, "retrieval/shrec07_watertight/cup_033.off");
  CliRun tiny = run("fingerprint " + mesh + " -q --delta 0.5 --rho 2e-7 -o " + dir.string());
  EXPECT_NE(tiny.status, 0);
  EXPECT_NE(tiny.err.find("rho (2e-07) must exceed delta (0.5)"), std::string::npos) << tiny.err;

  std::ofstream(dir / "junk.fp") << "junk";
  CliRun junk = run("info " + (dir / "junk.fp").string());
  EXPECT_NE(junk.status, 0);
  EXPECT_NE(junk.err.find("bad magic"), std::string::npos) << junk.err;
}

TEST(Cli, EveryDoorChecksItsInputWithOneLine) {
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res4.ply");
  const fs::path dir = scratch();
  auto expect_refused = [](const CliRun& r, const std::string& part, int status) {
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("shapeprint: error: ", 0), 0u) << r.err;
  };
  expect_refused(run("fingerprint --m 0 " + mesh), "--m: must be > 0, not 0", 105);
  expect_refused(run("fingerprint --jobs -1 " + mesh), "--jobs: must be >= 0, not -1", 105);
  // --rho takes one value per flag, so the inputs after it stay inputs; a file in its place is
  // named.
  EXPECT_EQ(run("fingerprint -q --rho 0.05 " + mesh + " " + mesh + " -o " + dir.string()).status,
            0);
  expect_refused(run("fingerprint --rho " + mesh + " " + mesh),
                 "--rho: took '" + mesh + "', which is not a number but a file", 105);
  expect_refused(run("db query " + (dir / "x.db").string() + " " + mesh + " --top -1"),
                 "--top: must be > 0", 105);
  fs::create_directories(dir / "folder.fp");
  expect_refused(run("info " + (dir / "folder.fp").string()), "is a directory", 4);
  std::ofstream(dir / "plain") << "x";
  expect_refused(run("fingerprint -q " + mesh + " -o " + (dir / "plain" / "out").string()),
                 "cannot create the output folder", 4);
  expect_refused(run("align -q " + mesh + " " + mesh + " -o " + (dir / "plain" / "out").string()),
                 "cannot create the output folder", 4);
  // A single triangle is a surface like any other (its box is flat, and Qhull stays quiet).
  std::ofstream(dir / "triangle.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const CliRun triangle = run("fingerprint -q " + (dir / "triangle.off").string());
  EXPECT_EQ(triangle.status, 0) << triangle.err;
  EXPECT_EQ(triangle.err, "");
  std::ofstream(dir / "square.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  const CliRun square = run("fingerprint -q " + (dir / "square.off").string());
  EXPECT_EQ(square.status, 0) << square.err;
  EXPECT_EQ(square.err, "");  // Qhull, which refuses flat inputs, prints nothing under -q
  // Nor does it on a sheet a few hundred-millionths of its size thick, where its narrow-hull
  // warnings used to come through.
  std::ofstream sheet(dir / "thin_sheet.off");
  sheet << "OFF\n6 4 0\n0 0 0\n1 0 0\n1 1 2e-8\n0 1 0\n0.5 0.5 1e-8\n0.2 0.7 3e-9\n"
        << "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 5\n";
  sheet.close();
  const CliRun thin = run("fingerprint -q " + (dir / "thin_sheet.off").string());
  EXPECT_EQ(thin.status, 0) << thin.err;
  EXPECT_EQ(thin.err, "");

  // File names up to the file system's 255 bytes, in UTF-8, work, and the text table cuts them
  // at character boundaries, every row as wide as the others.
  std::string long_stem;
  for (int i = 0; i < 120; ++i) long_stem += "\u00e9";  // 240 bytes
  fs::copy_file(mesh, dir / (long_stem + ".ply"));
  fs::copy_file(mesh, dir / "\u540d\u524d.ply");
  const CliRun long_name = run("fingerprint -q '" + (dir / (long_stem + ".ply")).string() + "' '" +
                               (dir / "\u540d\u524d.ply").string() + "'");
  ASSERT_EQ(long_name.status, 0) << long_name.err;
  EXPECT_TRUE(fs::exists(dir / (long_stem + ".fp")));
  const CliRun table = run("matrix '" + (dir / (long_stem + ".fp")).string() + "' '" +
                           (dir / "\u540d\u524d.fp").string() + "'");
  ASSERT_EQ(table.status, 0) << table.err;
  std::istringstream lines(table.out);
  std::string line;
  std::getline(lines, line);  // the header
  std::getline(lines, line);
  // 16 columns of two-byte characters, then the first value.
  EXPECT_EQ(line.rfind(long_stem.substr(0, 32) + "    1.000", 0), 0u) << line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("\u540d\u524d            " + std::string("    "), 0), 0u) << line;
}

TEST(Cli, AShapeComparedWithAFingerprintGetsItsParameters) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/reconstruction/bun_zipper_res3.ply");
  SHAPEPRINT_REQUIRE_DATA(b, "bunny/reconstruction/bun_zipper_res2.ply");
  const fs::path dir = scratch();
  // The .fp's rho is not what b's own size would resolve to.
  ASSERT_EQ(run("fingerprint -q --rho 0.03 " + a + " -o " + dir.string()).status, 0);
  const std::string fp = (dir / "bun_zipper_res3.fp").string();
  for (const std::string command : {"compare", "overlap", "matrix"}) {
    const CliRun r = run(command + " " + fp + " " + b + " --json");
    EXPECT_EQ(r.status, 0) << command << ": " << r.err;
    EXPECT_NE(r.err.find("parameters of " + fp), std::string::npos) << r.err;
  }
  // The same figure as fingerprinting b with those parameters by hand.
  ASSERT_EQ(run("fingerprint -q --rho 0.03 --delta " +
                shapeprint::significant(shapeprint::read_fingerprint(fp).params.sampling.delta) +
                " " + b + " -o " + dir.string())
                .status,
            0);
  const auto by_hand = nlohmann::json::parse(
      run("compare " + fp + " " + (dir / "bun_zipper_res2.fp").string() + " --json").out);
  const auto mixed = nlohmann::json::parse(run("compare -q " + fp + " " + b + " --json").out);
  EXPECT_EQ(mixed["matches"], by_hand["matches"]);
}

TEST(Cli, CompactFingerprintFilesAreSmallerAndMeetShapesInTheirForm) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/reconstruction/bun_zipper_res3.ply");
  SHAPEPRINT_REQUIRE_DATA(b, "bunny/reconstruction/bun_zipper_res2.ply");
  const fs::path dir = scratch(), whole = dir / "whole", compact = dir / "compact",
                 keys = dir / "keys";
  ASSERT_EQ(run("fingerprint -q " + a + " " + b + " -o " + whole.string()).status, 0);
  ASSERT_EQ(
      run("fingerprint -q --entries compact " + a + " " + b + " -o " + compact.string()).status, 0);
  ASSERT_EQ(run("fingerprint -q --entries keys-only " + a + " -o " + keys.string()).status, 0);
  const std::string name = "bun_zipper_res3.fp";
  EXPECT_LT(fs::file_size(compact / name), fs::file_size(whole / name) / 3);
  EXPECT_LT(fs::file_size(keys / name), fs::file_size(compact / name) / 4);
  const auto info = nlohmann::json::parse(run("info --json " + (compact / name).string()).out);
  EXPECT_EQ(info["entries_form"], "compact");
  // Two compact files compare as the whole ones do, up to a chance agreement of 16-bit keys; a
  // shape beside a compact file is put in its form; whole against compact is refused.
  auto matches = [&](const std::string& x, const std::string& y) {
    const CliRun r = run("compare -q " + x + " " + y + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out)["matches"].get<int>();
  };
  const int whole_matches =
      matches((whole / name).string(), (whole / "bun_zipper_res2.fp").string());
  const int compact_matches =
      matches((compact / name).string(), (compact / "bun_zipper_res2.fp").string());
  EXPECT_GE(compact_matches, whole_matches);
  EXPECT_LE(compact_matches, whole_matches + 2);
  EXPECT_EQ(matches((compact / name).string(), b), compact_matches);
  const CliRun mixed =
      run("compare " + (whole / name).string() + " " + (compact / "bun_zipper_res2.fp").string());
  EXPECT_EQ(mixed.status, 7) << mixed.err;
  EXPECT_NE(mixed.err.find("key bits 64 vs 16"), std::string::npos) << mixed.err;
}

TEST(Cli, VerifyRefusesAnOriginalNotMadeForAuthentication) {
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res3.ply");
  const fs::path dir = scratch();
  ASSERT_EQ(run("fingerprint -q " + mesh + " -o " + dir.string()).status, 0);
  const CliRun r = run("verify " + (dir / "bun_zipper_res3.fp").string() + " " + mesh);
  EXPECT_EQ(r.status, 7) << r.err;
  EXPECT_NE(r.err.find("--fragile"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(Cli, VerifyReportsEveryVertexInTheInputsNumbering) {
  using namespace shapeprint;
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res3.ply");
  const fs::path dir = scratch();
  ASSERT_EQ(run("fingerprint -q --fragile " + mesh + " -o " + dir.string()).status, 0);
  // The same mesh with an unreferenced vertex first: cleaning drops it, so every index moves.
  const MeshArrays original = read_mesh_arrays(mesh);
  MeshArrays padded;
  padded.vertices.push_back(original.vertices[0] + Eigen::Vector3d(1, 1, 1));
  padded.vertices.insert(padded.vertices.end(), original.vertices.begin(), original.vertices.end());
  for (const Eigen::Vector3i& t : original.triangles)
    padded.triangles.push_back(t + Eigen::Vector3i::Ones());
  Surface suspect;
  suspect.vertices = padded.vertices;
  suspect.triangles = padded.triangles;
  const std::string path = (dir / "padded.ply").string();
  write_surface(suspect, path);
  const std::string regions = (dir / "regions.ply").string();
  const CliRun r = run("verify " + (dir / "bun_zipper_res3.fp").string() + " " + path +
                       " --json --vertices -o " + regions);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto status = nlohmann::json::parse(r.out)["vertex_status"];
  ASSERT_EQ(status.size(), padded.vertices.size());
  EXPECT_EQ(status[0], 0);  // dropped: not covered
  std::size_t unchanged = 0;
  for (std::size_t i = 1; i < status.size(); ++i) unchanged += status[i] == 1;
  EXPECT_GT(unchanged, 0.95 * original.vertices.size());
  EXPECT_EQ(read_mesh_arrays(regions).vertices.size(), padded.vertices.size());
  EXPECT_EQ(read_mesh_arrays(regions).triangles, padded.triangles);
}

TEST(Cli, AbsurdRequestsAreRefusedAtOnceNamingTheParameterToChange) {
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper.ply");
  const fs::path dir = scratch();
  const std::string out = " -o " + dir.string();
  // 1.8e12 shingles: refused before any progress is drawn or memory taken, one line.
  CliRun fine = run("fingerprint " + mesh + " --delta 1e-7" + out);
  EXPECT_EQ(fine.status, 6);  // the resource limits (README, "Exit status")
  EXPECT_NE(fine.err.find(mesh + ": needs about 1.8"), std::string::npos) << fine.err;
  EXPECT_NE(fine.err.find("shingles (limit 1e+07) at delta = 1e-07; choose a larger --delta"),
            std::string::npos)
      << fine.err;
  EXPECT_EQ(fine.err.find("shingles ["), std::string::npos) << fine.err;         // no progress bar
  EXPECT_EQ(std::count(fine.err.begin(), fine.err.end(), '\n'), 2) << fine.err;  // + parameters
  // A tiny rho asks for 3.6e11 quadrature points.
  CliRun narrow = run("fingerprint " + mesh + " -q --rho 1e-5 --delta 1e-6" + out);
  EXPECT_EQ(narrow.status, 6);
  EXPECT_NE(narrow.err.find("quadrature points (limit 2e+08) at spacing 4e-07; choose a larger "
                            "--rho or --quadrature-spacing"),
            std::string::npos)
      << narrow.err;
  // m beyond what a .fp file holds is a parameter error, not std::bad_alloc.
  CliRun huge = run("fingerprint " + mesh + " -q --m 100000000" + out);
  EXPECT_EQ(huge.status, 2);  // a parameter
  EXPECT_NE(huge.err.find("m (100000000) must be at most 1000000"), std::string::npos) << huge.err;
  // In a batch with --keep-going an oversized shape is skipped like an unreadable one: at
  // delta 1e-5 the bunny needs 1.8e8 shingles, a millimetre tetrahedron 5000.
  const std::string small = (dir / "small.off").string();
  std::ofstream(small) << "OFF\n4 4 0\n0 0 0\n0.001 0 0\n0 0.001 0\n0 0 0.001\n"
                          "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  CliRun batch = run("fingerprint " + mesh + " " + small + " -q --delta 1e-5 --keep-going" + out);
  EXPECT_EQ(batch.status, 1);
  EXPECT_NE(batch.err.find("skipped " + mesh + ": needs about 1.8"), std::string::npos)
      << batch.err;
  EXPECT_TRUE(fs::exists(dir / "small.fp"));
  EXPECT_FALSE(fs::exists(dir / "bun_zipper.fp"));
}

namespace {

/// Runs the CLI with `args`. With `watch` set, waits until a file whose name starts with `watch`
/// appears in `folder` (the hidden temporary of an atomic write), then after `delay` kills the
/// run with SIGKILL. Returns whether it was killed while that file existed.
bool run_and_kill_mid_write(const std::vector<std::string>& args, const fs::path& folder,
                            const std::string& watch, std::chrono::microseconds delay) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(SHAPEPRINT_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SHAPEPRINT_CLI, argv.data());
    _exit(127);
  }
  auto temporary_exists = [&] {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec))
      if (entry.path().filename().string().starts_with(watch)) return true;
    return false;
  };
  int status = 0;
  bool killed = false;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (!watch.empty() && temporary_exists()) {
      std::this_thread::sleep_for(delay);
      killed = temporary_exists();
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return killed;
}

}  // namespace

TEST(Cli, AKilledFingerprintRunNeverLeavesAPartialFileUnderTheFinalName) {
  // A 44 MB fingerprint (m = 10^6) of a small mesh, so that writing takes tens of milliseconds:
  // the run is killed while its temporary file is being written, at several points of the write,
  // and whatever exists under the final name must then be a whole fingerprint.
  const fs::path dir = scratch();
  const std::string mesh = (dir / "tetrahedron.off").string();
  std::ofstream(mesh) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                         "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const fs::path out = dir / "out", target = out / "tetrahedron.fp";
  const std::vector<std::string> args = {"fingerprint", mesh,  "-q", "--m",       "1000000",
                                         "--delta",     "0.2", "-o", out.string()};
  fs::create_directories(out);
  run_and_kill_mid_write(args, out, "", std::chrono::microseconds(0));  // runs to the end
  ASSERT_TRUE(fs::exists(target));
  const std::uintmax_t size = fs::file_size(target);
  EXPECT_GT(size, 44'000'000u);
  int mid_write = 0;
  for (int k = 0; k < 8; ++k) {
    fs::remove_all(out);
    fs::create_directories(out);
    const auto delay = std::chrono::microseconds(2000 * k);  // 0 to 14 ms into the write
    mid_write += run_and_kill_mid_write(args, out, ".tetrahedron.fp.partial", delay);
    if (fs::exists(target)) {
      EXPECT_EQ(fs::file_size(target), size) << "kill " << delay.count() << " us into the write";
      EXPECT_NO_THROW(shapeprint::read_fingerprint(target.string()));
    }
  }
  std::printf("of 8 kills, %d landed while the temporary file was being written\n", mid_write);
  EXPECT_GT(mid_write, 0);
}

TEST(Cli, KeepGoingFingerprintsEveryReadableInputAndNamesTheOthers) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/cup_033.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/cup_034.off");
  const fs::path dir = scratch();
  const std::string bad = (dir / "bad.off").string(), missing = (dir / "missing.ply").string();
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  const std::string inputs = a + " " + bad + " " + b + " " + missing;

  // By default the first bad input stops the batch and nothing is written.
  const fs::path strict = dir / "strict";
  CliRun stop = run("fingerprint " + inputs + " -q --m 50 -o " + strict.string());
  EXPECT_NE(stop.status, 0);
  EXPECT_FALSE(fs::exists(strict / "cup_033.fp"));

  const fs::path out = dir / "kept";
  CliRun r = run("fingerprint " + inputs + " -q --m 50 --json --keep-going -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(fs::exists(out / "cup_033.fp"));
  EXPECT_TRUE(fs::exists(out / "cup_034.fp"));
  EXPECT_EQ(nlohmann::json::parse(r.out).size(), 2u);
  EXPECT_NE(r.err.find("skipped " + bad + ": line 6: face 0 refers to a vertex out of range"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("skipped " + missing + ": no such file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 of 4 inputs were skipped"), std::string::npos) << r.err;
  // The good ones are what they would be alone with the same parameters.
  const fs::path alone = dir / "alone";
  const auto header = nlohmann::json::parse(
      run("info " + (out / "cup_033.fp").string() + " --json").out)["parameters"];
  ASSERT_EQ(run("fingerprint " + a + " " + b + " -q --m 50 -o " + alone.string()).status, 0);
  std::ifstream x(out / "cup_033.fp", std::ios::binary), y(alone / "cup_033.fp", std::ios::binary);
  EXPECT_TRUE(std::equal(std::istreambuf_iterator<char>(x), std::istreambuf_iterator<char>(),
                         std::istreambuf_iterator<char>(y), std::istreambuf_iterator<char>()));
  EXPECT_EQ(header["m"], 50);

  // matrix compares the readable ones.
  CliRun matrix = run("matrix " + inputs + " -q --m 50 --json --keep-going");
  EXPECT_EQ(matrix.status, 1) << matrix.err;
  const auto names = nlohmann::json::parse(matrix.out)["names"];
  EXPECT_EQ(names, nlohmann::json::parse(R"(["cup_033", "cup_034"])"));
  EXPECT_NE(matrix.err.find("2 of 4 inputs were skipped"), std::string::npos) << matrix.err;
}

TEST(Cli, IncompatibleFingerprintsAreAnErrorNotANumber) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  const fs::path d1 = scratch() / "m100", d2 = scratch() / "m200";
  ASSERT_EQ(run("fingerprint " + a + " -q --m 100 -o " + d1.string()).status, 0);
  ASSERT_EQ(run("fingerprint " + a + " -q --m 200 -o " + d2.string()).status, 0);
  CliRun r =
      run("compare " + (d1 / "fourleg_398.fp").string() + " " + (d2 / "fourleg_398.fp").string());
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("m 100 vs 200"), std::string::npos) << r.err;
}

TEST(Cli, SignProjectionCodesAreRecordedAndNotMixedWithQuantised) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/fourleg_398.off");
  const fs::path lsh = scratch() / "lsh", plain = scratch() / "plain";
  ASSERT_EQ(run("fingerprint " + a +
                " -q --m 100 --signature sign-projections --projection-bits 20"
                " --alpha-bins 8 --beta-bins 8 -o " +
                lsh.string())
                .status,
            0);
  ASSERT_EQ(
      run("fingerprint " + a + " -q --m 100 --alpha-bins 8 --beta-bins 8 -o " + plain.string())
          .status,
      0);
  CliRun info = run("info " + (lsh / "fourleg_398.fp").string() + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto header = nlohmann::json::parse(info.out)["parameters"];
  EXPECT_EQ(header["signature_code"], "sign-projections");
  EXPECT_EQ(header["projection_bits"], 20);
  CliRun r = run("compare " + (lsh / "fourleg_398.fp").string() + " " +
                 (plain / "fourleg_398.fp").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("signature_code"), std::string::npos) << r.err;
  EXPECT_EQ(run("fingerprint " + a + " --signature md5").status == 0, false);
}

TEST(Cli, RangeScansGetTheScanPresetMeshesTheWholeShapeDefaults) {
  SHAPEPRINT_REQUIRE_DATA(scan, "bunny/scans/bun045.ply");
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res2.ply");
  const fs::path dir = shapeprint::fixtures::scratch_dir();
  fs::create_directories(dir);
  auto fingerprint = [&](const std::string& input, const std::string& flags) {
    const CliRun r = run("fingerprint " + input + " -o " + dir.string() + flags);
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string fp = (dir / (fs::path(input).stem().string() + ".fp")).string();
    const CliRun info = run("info " + fp + " --json");
    EXPECT_EQ(info.status, 0) << info.err;
    return std::make_pair(r.err, nlohmann::json::parse(info.out)["parameters"]);
  };
  const double scan_diagonal = shapeprint::bounding_box_diagonal(shapeprint::read_surface(scan));
  const auto [scan_err, scan_params] = fingerprint(scan, "");
  EXPECT_NE(scan_err.find("range scans"), std::string::npos) << scan_err;
  EXPECT_NEAR(scan_params["rho"].get<double>(), 0.075 * scan_diagonal, 0.001 * scan_diagonal);
  EXPECT_NEAR(scan_params["delta"].get<double>(), 0.011 * scan_diagonal, 0.0002 * scan_diagonal);
  // An explicit length wins over the preset; a mesh keeps the whole-shape defaults.
  EXPECT_EQ(fingerprint(scan, " --rho 0.05").second["rho"].get<double>(), 0.05);
  const double mesh_diagonal = shapeprint::bounding_box_diagonal(shapeprint::read_surface(mesh));
  const auto [mesh_err, mesh_params] = fingerprint(mesh, "");
  EXPECT_EQ(mesh_err.find("range scans"), std::string::npos);
  EXPECT_NEAR(mesh_params["rho"].get<double>(), 0.25 * mesh_diagonal, 0.001 * mesh_diagonal);
  fs::remove_all(dir);
}

TEST(Cli, TheExitStatusTellsTheKindOfError) {
  const fs::path dir = scratch();
  EXPECT_EQ(run("info " + (dir / "missing.fp").string()).status, 3);
  const std::string garbage = (dir / "garbage.off").string();
  std::ofstream(garbage) << "this is not a mesh\n";
  EXPECT_EQ(run("fingerprint " + garbage).status, 5);
  EXPECT_EQ(run("db info " + (dir / "none.db").string()).status, 8);
  const std::string mesh = (dir / "tet.off").string();
  std::ofstream(mesh) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                         "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  ASSERT_EQ(run("fingerprint " + mesh + " -q --m 10 -o " + (dir / "a").string()).status, 0);
  ASSERT_EQ(run("fingerprint " + mesh + " -q --m 20 -o " + (dir / "b").string()).status, 0);
  EXPECT_EQ(
      run("compare " + (dir / "a/tet.fp").string() + " " + (dir / "b/tet.fp").string()).status, 7);
  EXPECT_EQ(run("fingerprint " + mesh + " -q --rho 0.001 --delta 0.01").status, 2);
}

TEST(Cli, DuplicatesGroupsCopiesWritesCsvAndRefusesBadInputOnOneLine) {
  SHAPEPRINT_REQUIRE_DATA(mesh, "bunny/reconstruction/bun_zipper_res3.ply");
  SHAPEPRINT_REQUIRE_DATA(cup, "retrieval/shrec07_watertight/cup_033.off");
  const fs::path dir = scratch();
  const shapeprint::Surface bunny = shapeprint::read_surface(mesh);
  const std::string copy = (dir / "copy.obj").string();
  shapeprint::write_surface(
      shapeprint::fixtures::resaved(
          shapeprint::transformed(bunny,
                                  shapeprint::fixtures::random_rigid_motion(3, 0.2).matrix()),
          shapeprint::fixtures::SavedPrecision::Float32),
      copy);
  const std::string csv = (dir / "pairs.csv").string();
  const CliRun found =
      run("duplicates -q --json " + mesh + " " + cup + " " + copy + " --csv " + csv);
  ASSERT_EQ(found.status, 0) << found.err;
  const auto j = nlohmann::json::parse(found.out);
  EXPECT_EQ(j["files"], 3);
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["members"], nlohmann::json({mesh, copy}));
  ASSERT_EQ(j["pairs"].size(), 1u);
  EXPECT_EQ(j["pairs"][0]["relation"], "copy");
  EXPECT_EQ(j["pairs"][0]["mirrored"], false);
  EXPECT_EQ(j["pairs"][0]["transform"].size(), 4u);
  std::ifstream in(csv);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text.rfind("a,b,relation,resemblance,verified,surface_share,containment,"
                       "verified_containment,mirrored,piece\n" +
                           mesh + "," + copy + ",copy,",
                       0),
            0u)
      << text;
  // The table names the group and the pair; --png draws one contact sheet per group.
  const fs::path sheets = dir / "sheets";
  const CliRun table =
      run("duplicates -q " + mesh + " " + cup + " " + copy + " --png " + sheets.string());
  EXPECT_NE(table.out.find("1 related pairs in 1 groups"), std::string::npos) << table.out;
  std::ifstream png(sheets / "group_001.png", std::ios::binary);
  char signature[4] = {};
  png.read(signature, 4);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  EXPECT_FALSE(fs::exists(sheets / "group_002.png"));

  auto expect_refused = [](const CliRun& r, const std::string& part, int status) {
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  const std::string fp = (dir / "bunny.fp").string();
  expect_refused(run("duplicates -q " + mesh + " " + fp), fp + ": duplicates fingerprints", 2);
  const std::string missing = (dir / "missing.ply").string();
  const CliRun gone = run("duplicates -q " + mesh + " " + missing);
  EXPECT_NE(gone.status, 0);
  EXPECT_NE(gone.err.find(missing), std::string::npos) << gone.err;
  expect_refused(run("duplicates -q --min 0 " + mesh + " " + cup), "--min", 105);
  std::ofstream(dir / "plain") << "x";
  expect_refused(
      run("duplicates -q " + mesh + " " + cup + " --png " + (dir / "plain" / "d").string()),
      "cannot create the output folder", 4);
  // A store's fingerprints join the same way, named by their stored names.
  const std::string db = (dir / "shapes.db").string();
  ASSERT_EQ(run("db init -q " + db + " --normalize diagonal").status, 0);
  ASSERT_EQ(run("db add -q " + db + " " + mesh + " " + cup + " " + copy).status, 0);
  const CliRun stored = run("duplicates -q --json --db " + db);
  ASSERT_EQ(stored.status, 0) << stored.err;
  const auto sj = nlohmann::json::parse(stored.out);
  ASSERT_EQ(sj["groups"].size(), 1u);
  EXPECT_EQ(sj["groups"][0]["members"], nlohmann::json({"bun_zipper_res3", "copy"}));
  EXPECT_EQ(sj["pairs"][0]["relation"], "copy");
  expect_refused(run("duplicates -q --db " + db + " " + mesh), "FILES (two or more) or --db", 2);
  // A keys-only store answers queries but cannot verify pairs: duplicates says so.
  const std::string keys_db = (dir / "keys.db").string();
  ASSERT_EQ(run("db init -q " + keys_db + " --normalize diagonal --entries keys-only").status, 0);
  ASSERT_EQ(run("db add -q " + keys_db + " " + mesh + " " + cup + " " + copy).status, 0);
  const CliRun keys_query = run("db query --json " + keys_db + " " + copy);
  ASSERT_EQ(keys_query.status, 0) << keys_query.err;
  const auto kq = nlohmann::json::parse(keys_query.out);
  ASSERT_EQ(kq.size(), 3u);
  EXPECT_EQ(kq[0]["name"], "copy");
  EXPECT_EQ(kq[1]["name"], "bun_zipper_res3");
  expect_refused(run("duplicates -q --db " + keys_db), keys_db + ": is a keys-only store", 8);
  // --keep-going relates what it can read, names the rest and exits 1.
  const CliRun kept = run("duplicates -q --json --keep-going " + mesh + " " + missing + " " + copy);
  EXPECT_EQ(kept.status, 1) << kept.err;
  EXPECT_NE(kept.err.find(missing), std::string::npos) << kept.err;
  EXPECT_EQ(nlohmann::json::parse(kept.out)["groups"].size(), 1u);
}
