// The database commands end to end on real meshes: db init/add/list/query/remove, embed,
// evaluate; both query paths agree; failures are one-line errors that leave the store intact;
// two processes adding at once both succeed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "postgres_server.h"
#include "scratch.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/store/fingerprint_store.h"
#include "shapeprint/util/format.h"
#include "test_support.h"
#include "version_1_store.h"

namespace fs = std::filesystem;

namespace {

using shapeprint::fixtures::CliRun;

CliRun run(const std::string& args) { return shapeprint::fixtures::run_cli(SHAPEPRINT_CLI, args); }

fs::path scratch() { return shapeprint::fixtures::scratch_dir(); }

std::size_t count_lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

/// db init with small fingerprints, then the two fourlegs and a cup with their labels.
void fill(const std::string& db, const std::string& data) {
  CliRun init = run("db init " + db + " --normalize diagonal --m 300 -q");
  ASSERT_EQ(init.status, 0) << init.err;
  const std::string dir = data + "/retrieval/shrec07_watertight/";
  CliRun add = run("db add " + db + " " + dir + "fourleg_398.off " + dir + "fourleg_386.off " +
                   dir + "cup_033.off --labels " + data + "/labels.tsv -q");
  ASSERT_EQ(add.status, 0) << add.err;
}

}  // namespace

TEST(DbCli, StoresQueriesAndEvaluatesRealMeshes) {
  SHAPEPRINT_REQUIRE_DATA(labels, "labels.tsv");
  const std::string data = fs::path(labels).parent_path().string();
  const std::string db = (scratch() / "shapes.db").string();
  fill(db, data);

  CliRun list = run("db list " + db + " --json");
  ASSERT_EQ(list.status, 0) << list.err;
  auto shapes = nlohmann::json::parse(list.out);
  ASSERT_EQ(shapes.size(), 3u);
  EXPECT_EQ(shapes[0]["label"], "fourleg");
  EXPECT_EQ(shapes[2]["label"], "cup");

  // A stored shape, re-read and fingerprinted again, finds itself first at resemblance 1, then
  // the other fourleg above the cup; the index and the exhaustive pass give the same answer.
  const std::string query = data + "/retrieval/shrec07_watertight/fourleg_398.off";
  CliRun all = run("db query " + db + " " + query + " --json --method exhaustive");
  ASSERT_EQ(all.status, 0) << all.err;
  auto results = nlohmann::json::parse(all.out);
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0]["name"], "fourleg_398");
  EXPECT_DOUBLE_EQ(results[0]["resemblance"].get<double>(), 1.0);
  EXPECT_EQ(results[0]["label"], "fourleg");
  EXPECT_EQ(results[1]["name"], "fourleg_386");
  EXPECT_GT(results[1]["resemblance"].get<double>(), results[2]["resemblance"].get<double>());
  CliRun indexed = run("db query " + db + " " + query + " --json --method index --min 0.3");
  CliRun scanned = run("db query " + db + " " + query + " --json --method exhaustive --min 0.3");
  ASSERT_EQ(indexed.status, 0) << indexed.err;
  EXPECT_EQ(indexed.out, scanned.out);
  // auto uses the index only when --min is at least the index's threshold (0.3 here).
  CliRun auto_high = run("db query " + db + " " + query + " --method auto --min 0.3");
  CliRun auto_low = run("db query " + db + " " + query + " --method auto --min 0.1");
  EXPECT_NE(auto_high.err.find("LSH candidates compared"), std::string::npos) << auto_high.err;
  EXPECT_NE(auto_low.err.find("3 stored fingerprints compared"), std::string::npos) << auto_low.err;
  EXPECT_EQ(auto_high.out, run("db query " + db + " " + query + " --method index --min 0.3").out);

  CliRun eval = run("evaluate " + db + " --json");
  ASSERT_EQ(eval.status, 0) << eval.err;
  auto scores = nlohmann::json::parse(eval.out);
  for (const char* key : {"nn", "first_tier", "second_tier", "e_measure", "dcg"}) {
    ASSERT_TRUE(scores.contains(key)) << key;
    EXPECT_GE(scores[key].get<double>(), 0.0);
    EXPECT_LE(scores[key].get<double>(), 1.0);
  }
  EXPECT_EQ(scores["per_class"]["fourleg"]["nn"], 1.0);  // the cup is alone: not a query
  EXPECT_EQ(scores["queries"], 2);

  // A changed copy (half the triangles) is not its original: the index must find it at a
  // resemblance below 1, and exactly as the exhaustive pass ranks it.
  const fs::path half = scratch() / "fourleg_half.ply";
  shapeprint::write_surface(shapeprint::fixtures::decimated(shapeprint::read_surface(query), 0.5),
                            half.string());
  CliRun near_index =
      run("db query " + db + " " + half.string() + " --json --method index --min 0.2");
  CliRun near_all =
      run("db query " + db + " " + half.string() + " --json --method exhaustive --min 0.2");
  ASSERT_EQ(near_index.status, 0) << near_index.err;
  EXPECT_EQ(near_index.out, near_all.out);
  const auto near = nlohmann::json::parse(near_index.out);
  ASSERT_GE(near.size(), 1u);
  EXPECT_EQ(near[0]["name"], "fourleg_398");
  EXPECT_GT(near[0]["resemblance"].get<double>(), 0.2);
  EXPECT_LT(near[0]["resemblance"].get<double>(), 1.0);

  // The map's distances are 1 - r: three shapes embed in the plane exactly.
  std::map<std::pair<std::string, std::string>, double> distance;
  for (const std::string name : {"fourleg_398", "fourleg_386", "cup_033"}) {
    CliRun q = run("db query " + db + " " + data + "/retrieval/shrec07_watertight/" + name +
                   ".off --json --method exhaustive");
    ASSERT_EQ(q.status, 0) << q.err;
    for (const auto& hit : nlohmann::json::parse(q.out))
      distance[{name, hit["name"]}] = 1 - hit["resemblance"].get<double>();
  }
  const std::string png = (fs::path(db).parent_path() / "embed.png").string();
  const std::string csv = (fs::path(db).parent_path() / "embed.csv").string();
  CliRun embed = run("embed " + db + " --png " + png + " --csv " + csv);
  ASSERT_EQ(embed.status, 0) << embed.err;
  EXPECT_GT(fs::file_size(png), 1000u);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "name,label,x,y");
  std::map<std::string, std::pair<double, double>> xy;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string name, label, x, y;
    std::getline(fields, name, ','), std::getline(fields, label, ',');
    std::getline(fields, x, ','), std::getline(fields, y, ',');
    xy[name] = {std::stod(x), std::stod(y)};
  }
  ASSERT_EQ(xy.size(), 3u);
  for (const auto& [pair, d] : distance) {
    const auto& [p, q] = pair;
    EXPECT_NEAR(std::hypot(xy[p].first - xy[q].first, xy[p].second - xy[q].second), d, 1e-3)
        << p << " - " << q;
  }

  ASSERT_EQ(run("db remove " + db + " cup_033").status, 0);
  EXPECT_EQ(nlohmann::json::parse(run("db list " + db + " --json").out).size(), 2u);
}

TEST(DbCli, UpgradeCopiesAVersion1StoreOfRealMeshesAndTheCopyFindsThem) {
  // A store left by a build before schema version 2, of two real meshes: refused with what to
  // do, copied by `db upgrade`, and the copy answers a query of a mesh with that mesh.
  SHAPEPRINT_REQUIRE_DATA(folder, "retrieval/shrec07_watertight");
  namespace fixtures = shapeprint::fixtures;
  const std::string old_db = (scratch() / "version1.db").string();
  const std::string new_db = (scratch() / "upgraded.db").string();
  const std::string fourleg = folder + "/fourleg_386.off", cup = folder + "/cup_034.off";
  ASSERT_EQ(run("db init -q " + new_db + " --normalize diagonal").status, 0);  // for its header
  const shapeprint::StoreHeader header = shapeprint::open_store(new_db)->header();
  fs::remove(new_db);
  std::vector<shapeprint::StoredShape> shapes;
  for (const std::string& path : {fourleg, cup}) {
    shapeprint::StoredShape s;
    s.fingerprint = shapeprint::fingerprint_surface(
        shapeprint::normalized(shapeprint::read_surface(path), shapeprint::Normalization::Diagonal),
        header.params);
    s.fingerprint.name = s.record.name = fs::path(path).stem().string();
    s.record.source = path;
    shapes.push_back(std::move(s));
  }
  fixtures::write_version_1_store(old_db, header, shapes);
  const CliRun refused = run("db list " + old_db);
  EXPECT_EQ(refused.status, 8) << refused.err;
  EXPECT_NE(refused.err.find("db upgrade"), std::string::npos) << refused.err;
  const CliRun upgraded = run("db upgrade " + old_db + " " + new_db);
  ASSERT_EQ(upgraded.status, 0) << upgraded.err;
  EXPECT_NE(upgraded.err.find("copied 2 shapes"), std::string::npos) << upgraded.err;
  const auto found = nlohmann::json::parse(run("db query --json " + new_db + " " + cup).out);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0]["name"], "cup_034");
  EXPECT_DOUBLE_EQ(found[0]["resemblance"].get<double>(), 1.0);
  EXPECT_EQ(found[0]["source"], cup);
  // The old store is still there as it was; a second upgrade into the copy is refused.
  EXPECT_EQ(run("db upgrade -q " + old_db + " " + new_db).status, 8);
  EXPECT_EQ(nlohmann::json::parse(run("db list --json " + new_db).out).size(), 2u);
  EXPECT_EQ(
      run("db upgrade -q " + (scratch() / "none.db").string() + " " + (scratch() / "x.db").string())
          .status,
      8);
}

TEST(DbCli, FailuresAreOneLineErrorsAndLoseNothing) {
  SHAPEPRINT_REQUIRE_DATA(labels, "labels.tsv");
  const std::string data = fs::path(labels).parent_path().string();
  const fs::path dir = scratch();
  const std::string db = (dir / "shapes.db").string();
  fill(db, data);
  auto expect_error = [&](const std::string& args, const std::string& needle) {
    CliRun r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  const std::string mesh = data + "/retrieval/shrec07_watertight/fourleg_398.off";
  expect_error("db add " + db + " " + mesh, "'fourleg_398' is already stored");
  expect_error("db init " + db + " --normalize diagonal", db + ": already exists");
  // A fingerprint made with other parameters is refused when added and when queried.
  const std::string fp = (dir / "fourleg_398.fp").string();
  ASSERT_EQ(run("fingerprint " + mesh + " -o " + dir.string() + " --m 200 -q").status, 0);
  expect_error("db add " + db + " " + fp, "other parameters");
  expect_error("db query " + db + " " + fp, "other parameters");
  const std::string garbage = (dir / "garbage.db").string();
  std::ofstream(garbage) << std::string(5000, 'z');
  expect_error("db list " + garbage, garbage + ": not a shapeprint database");
  expect_error("db query " + (dir / "missing.db").string() + " " + mesh, "no such database");
  expect_error("db init " + (dir / "absolute.db").string(), "give --delta and --rho");
  EXPECT_EQ(nlohmann::json::parse(run("db list " + db + " --json").out).size(), 3u);
}

TEST(DbCli, AFingerprintMadeWithoutTheStoresNormalisationIsRefusedNamingIt) {
  SHAPEPRINT_REQUIRE_DATA(labels, "labels.tsv");
  const std::string data = fs::path(labels).parent_path().string();
  const fs::path dir = scratch();
  const std::string db = (dir / "shapes.db").string();
  fill(db, data);
  const std::string mesh = data + "/retrieval/shrec07_watertight/fourleg_398.off";
  // The store's own delta and rho, but the mesh in its file units (diagonal ~1.9e2).
  const auto header = nlohmann::json::parse(run("db info " + db + " --json").out)["parameters"];
  const std::string same_parameters =
      " --m 300 --delta " + shapeprint::significant(header["delta"].get<double>()) + " --rho " +
      shapeprint::significant(header["rho"].get<double>());
  ASSERT_EQ(run("fingerprint -q " + mesh + same_parameters + " -o " + dir.string()).status, 0);
  const std::string fp = (dir / "fourleg_398.fp").string();
  for (const std::string command : {"db query ", "db add "}) {
    const CliRun r = run(command + db + " " + fp);
    EXPECT_EQ(r.status, 7) << command << r.err;
    EXPECT_NE(r.err.find("was not made with the diagonal normalisation"), std::string::npos)
        << r.err;
  }
  EXPECT_EQ(nlohmann::json::parse(run("db list " + db + " --json").out).size(), 3u);

  // A .fp made from the normalised mesh is stored under its file's name.
  const std::string normalised = (dir / "unit.off").string();
  const shapeprint::Surface surface = shapeprint::read_surface(mesh);
  shapeprint::write_surface(shapeprint::normalized(surface, shapeprint::Normalization::Diagonal),
                            normalised);
  ASSERT_EQ(run("fingerprint -q " + normalised + same_parameters + " -o " + dir.string()).status,
            0);
  fs::copy_file(dir / "unit.fp", dir / "renamed.fp");
  const CliRun add = run("db add -q " + db + " " + (dir / "renamed.fp").string());
  ASSERT_EQ(add.status, 0) << add.err;
  const std::string names = run("db list " + db).out;
  EXPECT_NE(names.find("renamed"), std::string::npos) << names;
}

TEST(DbCli, LabelsThatNameNothingAreRefusedNotIgnored) {
  SHAPEPRINT_REQUIRE_DATA(labels, "labels.tsv");
  const std::string data = fs::path(labels).parent_path().string();
  const fs::path dir = scratch();
  const std::string db = (dir / "shapes.db").string();
  fill(db, data);
  // A labels file made for other files.
  std::ofstream(dir / "wrong.tsv") << "file\tlabel\nnot_here.off\tteddy\n";
  const std::string teddy = data + "/retrieval/shrec07_watertight/teddy_162.off";
  const CliRun add =
      run("db add -q " + db + " " + teddy + " --labels " + (dir / "wrong.tsv").string());
  EXPECT_EQ(add.status, 2) << add.err;
  EXPECT_NE(add.err.find("the labels name none of the 1 inputs"), std::string::npos) << add.err;
  EXPECT_EQ(nlohmann::json::parse(run("db list " + db + " --json").out).size(), 3u);
  const CliRun evaluate = run("evaluate " + db + " --labels " + (dir / "wrong.tsv").string());
  EXPECT_EQ(evaluate.status, 2) << evaluate.err;
  const CliRun embed = run("embed " + db + " --exclude-label nosuch");
  EXPECT_NE(embed.status, 0);
  EXPECT_NE(embed.err.find("no stored shape has the label 'nosuch'"), std::string::npos)
      << embed.err;
}

TEST(DbCli, KeepGoingStoresTheGoodFilesAndNamesTheBadOnes) {
  SHAPEPRINT_REQUIRE_DATA(a, "retrieval/shrec07_watertight/cup_033.off");
  SHAPEPRINT_REQUIRE_DATA(b, "retrieval/shrec07_watertight/cup_034.off");
  const fs::path dir = scratch();
  const std::string db = (dir / "shapes.db").string(), bad = (dir / "bad.off").string();
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  ASSERT_EQ(run("db init " + db + " --normalize diagonal --m 100 -q").status, 0);
  // All or nothing by default ...
  CliRun strict = run("db add " + db + " " + a + " " + bad + " -q");
  EXPECT_NE(strict.status, 0);
  EXPECT_EQ(nlohmann::json::parse(run("db list " + db + " --json").out).size(), 0u);
  // ... the good ones with --keep-going, the bad one named.
  CliRun kept = run("db add " + db + " " + a + " " + bad + " " + b + " -q --keep-going");
  EXPECT_EQ(kept.status, 1);
  EXPECT_NE(kept.err.find("skipped " + bad + ": line 6: face 0 refers to a vertex out of range"),
            std::string::npos)
      << kept.err;
  EXPECT_NE(kept.err.find("1 of 3 inputs were skipped"), std::string::npos) << kept.err;
  const auto list = nlohmann::json::parse(run("db list " + db + " --json").out);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["name"], "cup_033");
  EXPECT_EQ(list[1]["name"], "cup_034");
}

TEST(DbCli, ConcurrentWritersAllSucceed) {
  // Three processes add three shapes each at once: their transactions overlap for the whole
  // run, so each store's locking (SQLite's busy wait, PostgreSQL's row locks) is exercised.
  const std::vector<std::vector<std::string>> batches = {
      {"teddy_172", "cup_034", "ant_081"},
      {"fish_224", "hand_184", "bust_301"},
      {"octopus_121", "airplane_061", "fourleg_386"}};
  SHAPEPRINT_REQUIRE_DATA(folder, "retrieval/shrec07_watertight");
  std::vector<std::string> locations = {
      (scratch() / "shared.db").string(),
      shapeprint::fixtures::PostgresServer::instance().create_database()};
  for (const std::string& db : locations) {
    ASSERT_EQ(run("db init '" + db + "' --normalize diagonal --m 200 -q").status, 0) << db;
    // Waits on the saved pids: `wait %2` fails in a non-interactive shell once job 2 has ended.
    std::string script, waits;
    for (std::size_t w = 0; w < batches.size(); ++w) {
      script += std::string(SHAPEPRINT_CLI) + " db add '" + db + "'";
      for (const std::string& name : batches[w]) script += " " + folder + "/" + name + ".off";
      script += " -q -j 1 & p" + std::to_string(w) + "=\\$!; ";
      waits += (w ? " && wait \\$p" : "wait \\$p") + std::to_string(w);
    }
    EXPECT_EQ(std::system(("bash -c \"" + script + waits + "\"").c_str()), 0) << db;
    CliRun list = run("db list '" + db + "' --json");
    ASSERT_EQ(list.status, 0) << list.err;
    std::set<std::string> stored;
    for (const auto& row : nlohmann::json::parse(list.out)) stored.insert(row["name"]);
    for (const auto& batch : batches)
      for (const std::string& name : batch) EXPECT_EQ(stored.count(name), 1u) << db << " " << name;
    EXPECT_EQ(stored.size(), 9u) << db;
  }
}

TEST(DbCli, DuplicatesOfAStoreJoinInTheDatabaseWhenItsIndexIsBandedLowEnough) {
  // A moved copy of a fourleg and an unrelated cup, in SQLite and PostgreSQL stores banded for
  // 0.05 (the database joins its index) and for 0.3 (the join runs in memory): one answer.
  SHAPEPRINT_REQUIRE_DATA(folder, "retrieval/shrec07_watertight");
  namespace fixtures = shapeprint::fixtures;
  const shapeprint::Surface fourleg = shapeprint::read_surface(folder + "/fourleg_386.off");
  const std::string moved = (scratch() / "fourleg_moved.ply").string();
  shapeprint::write_surface(
      fixtures::mapped(fourleg, fixtures::random_rigid_motion(5, 1.0).matrix()), moved);
  const std::string inputs = folder + "/fourleg_386.off " + moved + " " + folder + "/cup_034.off";
  std::optional<nlohmann::json> first;
  for (const std::string& threshold : {"0.05", "0.3"})
    for (const std::string& db :
         {(scratch() / ("t" + threshold + ".db")).string(),
          shapeprint::fixtures::PostgresServer::instance().create_database()}) {
      SCOPED_TRACE(db + " banded for " + threshold);
      ASSERT_EQ(run("db init '" + db + "' --normalize diagonal -q --threshold " + threshold).status,
                0);
      ASSERT_EQ(run("db add -q '" + db + "' " + inputs).status, 0);
      const CliRun found = run("duplicates --json --db '" + db + "'");
      ASSERT_EQ(found.status, 0) << found.err;
      const auto j = nlohmann::json::parse(found.out);
      EXPECT_EQ(j["groups"],
                nlohmann::json::parse(R"([{"members": ["fourleg_386", "fourleg_moved"]}])"));
      const bool in_database = threshold == std::string("0.05");
      EXPECT_EQ(found.err.find("the database joined its LSH index") != std::string::npos,
                in_database)
          << found.err;
      if (!first) first = j;
      EXPECT_EQ(j["pairs"], (*first)["pairs"]);
    }
}
