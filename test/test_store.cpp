// The shape database: the same contract on both backends (SQLite file, PostgreSQL server) —
// parameters fixed at creation, all-or-nothing batches, an LSH index that finds what an
// exhaustive pass finds, clear errors on corrupt or foreign stores.
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "postgres_server.h"
#include "scratch.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/store/fingerprint_for_store.h"
#include "shapeprint/store/fingerprint_store.h"
#include "shapeprint/store/upgrade_store.h"
#include "shapeprint/util/error.h"
#include "store_fixtures.h"
#include "version_1_store.h"

using namespace shapeprint;
using namespace shapeprint::fixtures;
namespace fs = std::filesystem;

namespace {

std::string scratch_file(const std::string& name) {
  return (fixtures::scratch_dir() / name).string();
}

/// Holds the write lock of a store the way another client's open write transaction does.
class WriteLock {
 public:
  explicit WriteLock(const std::string& where) {
    if (is_server_location(where)) {
      pg_ = PQconnectdb(where.c_str());
      PQclear(PQexec(pg_, "BEGIN"));
      PQclear(PQexec(pg_, "LOCK TABLE shapes IN SHARE ROW EXCLUSIVE MODE"));
    } else {
      sqlite3_open(where.c_str(), &sqlite_);
      sqlite3_exec(sqlite_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
    }
  }
  ~WriteLock() {
    if (pg_) PQfinish(pg_);  // closing the connection aborts its transaction
    if (sqlite_) sqlite3_close(sqlite_);
  }

 private:
  PGconn* pg_ = nullptr;
  sqlite3* sqlite_ = nullptr;
};

class Store : public testing::TestWithParam<std::string> {
 protected:
  /// A location where no store exists yet.
  std::string fresh_location() {
    if (GetParam() == "sqlite") return scratch_file("store_" + std::to_string(++count_) + ".db");
    return fixtures::PostgresServer::instance().create_database();
  }
  int count_ = 0;
};

}  // namespace

TEST_P(Store, KeepsWhatIsAddedAndRemovesByName) {
  const std::string where = fresh_location();
  {
    auto store = create_store(where, small_header());
    const Fingerprint a = synthetic("a", 1);
    store->add({stored(a, "cup"), stored(synthetic("b", 2), "cup"), stored(synthetic("c", 3))});
  }
  auto store = open_store(where);  // everything survives reopening
  EXPECT_EQ(store->header().params, small_params());
  EXPECT_EQ(store->header().normalization, Normalization::Diagonal);
  EXPECT_EQ(names(*store), (std::vector<std::string>{"a", "b", "c"}));
  const std::vector<ShapeRecord> records = store->list();
  EXPECT_EQ(records[0].label, "cup");
  EXPECT_EQ(records[2].label, "");
  EXPECT_EQ(records[1].source, "/data/b.off");

  const std::vector<StoredShape> loaded = store->load({records[0].id});
  ASSERT_EQ(loaded.size(), 1u);
  const Fingerprint expected = synthetic("a", 1);
  const Fingerprint& back = loaded[0].fingerprint;
  EXPECT_EQ(back.key_bits, 16);  // the compact form
  EXPECT_EQ(estimate_resemblance(back, store->stored_form(expected)).matches, 200);
  EXPECT_EQ(back.num_shingles, expected.num_shingles);
  EXPECT_EQ(back.num_distinct, expected.num_distinct);
  for (int j : {0, 7, 199}) {  // locations kept, within their quantisation (box extent 0.9)
    EXPECT_LT((back.entries[j].centre - expected.entries[j].centre).norm(), 2e-5);
    EXPECT_GT(back.entries[j].normal.dot(expected.entries[j].normal), 0.99999);
  }

  store->remove({"b"});
  EXPECT_EQ(names(*store), (std::vector<std::string>{"a", "c"}));
  EXPECT_THROW(store->remove({"c", "nope"}), InputError);
  EXPECT_EQ(names(*store), (std::vector<std::string>{"a", "c"}));  // all or nothing
}

TEST_P(Store, AKeysOnlyStoreAnswersQueriesSaysItHasNoLocationsAndRemovesItsIndexRows) {
  StoreHeader header = small_header();
  header.entries = EntryForm::KeysOnly;
  const std::string where = fresh_location();
  const Fingerprint a = synthetic("a", 1);
  create_store(where, header)->add({stored(a), stored(synthetic("b", 2, &a, 0.6))});
  auto store = open_store(where);
  EXPECT_EQ(store->header().entries, EntryForm::KeysOnly);
  const std::vector<StoredShape> loaded = store->load({});
  ASSERT_EQ(loaded.size(), 2u);
  for (const StoredShape& s : loaded) EXPECT_FALSE(s.fingerprint.has_locations);
  // What the keys alone answer: the estimate, by the index and by the exhaustive pass.
  const double r = estimate_resemblance(loaded[0].fingerprint, loaded[1].fingerprint).resemblance;
  EXPECT_NEAR(r, 0.6, 0.12);
  const std::vector<std::uint64_t> keys = store->stored_keys(a);
  EXPECT_EQ(store->lsh_candidates(keys),
            (std::vector<std::int64_t>{loaded[0].record.id, loaded[1].record.id}));
  const std::vector<Match> best = store->load_keys({}).query(keys, 2, 0);
  EXPECT_EQ(best[0].matches, 200);
  EXPECT_DOUBLE_EQ(best[1].resemblance, r);
  // What needs locations is refused, not answered from zeros.
  EXPECT_THROW(overlap_hints(loaded[0].fingerprint, loaded[1].fingerprint), IncompatibleError);
  // Removing a shape removes its index rows (found from its keys).
  store->remove({"a"});
  EXPECT_EQ(store->lsh_candidates(keys), (std::vector<std::int64_t>{loaded[1].record.id}));
  EXPECT_TRUE(store->lsh_candidates(store->stored_keys(synthetic("c", 3))).empty());
}

TEST_P(Store, AVersion1StoreIsCopiedIntoANewOneWithEveryShapeAndLeftAsItWas) {
  const std::string old_location = fresh_location();
  std::vector<StoredShape> shapes;
  const Fingerprint a = synthetic("it's \"a\"", 1);
  shapes.push_back(stored(a, "cup"));
  shapes.push_back(stored(synthetic("b\tc", 2, &a, 0.5), "mug"));
  shapes.push_back(stored(synthetic("d", 3)));
  write_version_1_store(old_location, small_header(), shapes);
  try {
    open_store(old_location);
    FAIL() << "opened a version 1 store";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("db upgrade"), std::string::npos) << e.what();
  }
  const std::string new_location = fresh_location();
  std::vector<std::size_t> progress;
  EXPECT_EQ(upgrade_store(old_location, new_location, EntryForm::Compact,
                          [&](std::size_t done, std::size_t total) {
                            EXPECT_EQ(total, 3u);
                            progress.push_back(done);
                          }),
            3u);
  EXPECT_EQ(progress.back(), 3u);
  auto store = open_store(new_location);
  EXPECT_EQ(store->header().params, small_params());
  EXPECT_EQ(store->header().normalization, Normalization::Diagonal);
  EXPECT_EQ(store->header().lsh.bands, small_header().lsh.bands);
  const std::vector<StoredShape> back = store->load({});
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].record.name, shapes[i].record.name);
    EXPECT_EQ(back[i].record.label, shapes[i].record.label);
    EXPECT_EQ(back[i].record.source, shapes[i].record.source);
    EXPECT_EQ(estimate_resemblance(back[i].fingerprint, store->stored_form(shapes[i].fingerprint))
                  .matches,
              200);
  }
  // The index of the new store finds what the old one held.
  EXPECT_EQ(store->lsh_candidates(store->stored_keys(a)),
            (std::vector<std::int64_t>{back[0].record.id, back[1].record.id}));
  // Nothing is replaced, and a store of this version has nothing to upgrade.
  EXPECT_THROW(upgrade_store(old_location, new_location, EntryForm::Compact), InputError);
  EXPECT_EQ(open_store(new_location)->list().size(), 3u);
  try {
    upgrade_store(new_location, fresh_location(), EntryForm::Compact);
    FAIL() << "upgraded a version 2 store";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing to upgrade"), std::string::npos) << e.what();
  }
}

TEST_P(Store, NamesLabelsAndSourcesWithQuotesSqlNewlinesAndNonAsciiRoundTripExactly) {
  const std::vector<std::string> awkward = {
      "it's \"quoted\"",           "x'); DROP TABLE shapes; --",
      "two\nlines\tand a tab",     "Hase \u00fcber Stra\u00dfe, \u5154\u5b50, \U0001F407",
      "back\\slash % _ wildcards",
  };
  const std::string where = fresh_location();
  {
    auto store = create_store(where, small_header());
    std::vector<StoredShape> batch;
    for (std::size_t i = 0; i < awkward.size(); ++i) {
      StoredShape s = stored(synthetic(awkward[i], i + 1), awkward[(i + 1) % awkward.size()]);
      s.record.source = "/data/" + awkward[(i + 2) % awkward.size()];
      batch.push_back(std::move(s));
    }
    store->add(std::move(batch));
  }
  auto store = open_store(where);
  const std::vector<ShapeRecord> records = store->list();
  ASSERT_EQ(records.size(), awkward.size());
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    EXPECT_EQ(records[i].name, awkward[i]);
    EXPECT_EQ(records[i].label, awkward[(i + 1) % awkward.size()]);
    EXPECT_EQ(records[i].source, "/data/" + awkward[(i + 2) % awkward.size()]);
    EXPECT_EQ(store->load({records[i].id})[0].fingerprint.name, awkward[i]);
  }
  // Removing by an awkward name removes that shape and no other.
  store->remove({awkward[1]});
  EXPECT_EQ(store->list().size(), awkward.size() - 1);
  EXPECT_EQ(names(*store)[1], awkward[2]);
}

TEST_P(Store, RefusesFingerprintsWithOtherParameters) {
  auto store = create_store(fresh_location(), small_header());
  FingerprintParams other = small_params();
  other.shingles.rho = 0.2;
  try {
    store->add({stored(synthetic("a", 1)), stored(synthetic("x", 2, nullptr, 0, other))});
    FAIL() << "accepted a fingerprint with another rho";
  } catch (const IncompatibleError& e) {
    EXPECT_NE(std::string(e.what()).find("rho"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(store->list().empty());
}

TEST_P(Store, AStoreOfAnEarlierAlgorithmKeepsItsShapesButComputesNoNewOnes) {
  // Its fingerprints would not meet what this build computes: adding or querying a shape must
  // fail with the reason, not label new signatures with the old algorithm.
  StoreHeader header = small_header();
  header.params.algorithm = kAlgorithmVersion - 1;
  const std::string where = fresh_location();
  auto store = create_store(where, header);
  store->add({stored(synthetic("a", 1, nullptr, 0, header.params))});
  Surface tetrahedron;
  tetrahedron.name = "tetrahedron.off";
  tetrahedron.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetrahedron.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  try {
    fingerprint_for_store(tetrahedron, *store);
    FAIL() << "computed a fingerprint for a store of algorithm " << header.params.algorithm;
  } catch (const IncompatibleError& e) {
    const std::string expected =
        "holds fingerprints of algorithm " + std::to_string(kAlgorithmVersion - 1) +
        ", and this build computes algorithm " + std::to_string(kAlgorithmVersion);
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
  }
  EXPECT_EQ(names(*open_store(where)), (std::vector<std::string>{"a"}));
}

TEST_P(Store, FailedBatchLeavesTheStoreAsItWas) {
  auto store = create_store(fresh_location(), small_header());
  store->add({stored(synthetic("a", 1))});
  try {
    store->add({stored(synthetic("b", 2)), stored(synthetic("a", 3))});
    FAIL() << "stored a second 'a'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'a' is already stored"), std::string::npos) << e.what();
  }
  EXPECT_EQ(names(*store), (std::vector<std::string>{"a"}));
}

TEST_P(Store, CreateNeverReplacesAnExistingStore) {
  const std::string where = fresh_location();
  create_store(where, small_header())->add({stored(synthetic("a", 1))});
  EXPECT_THROW(create_store(where, small_header()), InputError);
  EXPECT_EQ(names(*open_store(where)), (std::vector<std::string>{"a"}));
}

TEST_P(Store, IndexFindsEveryShapeTheExhaustivePassFindsAboveTheThreshold) {
  auto store = create_store(fresh_location(), small_header());
  const Fingerprint query = synthetic("query", 99);
  std::vector<StoredShape> batch;
  for (int i = 0; i < 300; ++i)
    batch.push_back(stored(synthetic("shape_" + std::to_string(i), 1000 + i, &query, i / 300.0)));
  store->add(batch);

  const std::vector<std::uint64_t> keys = store->stored_keys(query);
  const std::vector<Match> exhaustive = store->load_keys({}).query(keys, 1000, 0.5);
  ASSERT_GT(exhaustive.size(), 100u);
  const std::vector<std::int64_t> candidates = store->lsh_candidates(keys);
  for (const Match& m : exhaustive)
    EXPECT_TRUE(std::binary_search(candidates.begin(), candidates.end(), m.id))
        << "missed id " << m.id << " at resemblance " << m.resemblance;
  // The index prunes: shapes sharing little with the query are rarely candidates.
  EXPECT_LT(candidates.size(), 250u);
  // Estimates agree with the fingerprints' own estimator.
  const std::vector<StoredShape> best = store->load({exhaustive[0].id});
  EXPECT_DOUBLE_EQ(
      exhaustive[0].resemblance,
      estimate_resemblance(best[0].fingerprint, store->stored_form(query)).resemblance);
}

TEST_P(Store, ConcurrentWritersBothSucceed) {
  const std::string where = fresh_location();
  create_store(where, small_header());
  auto writer = [&](const std::string& prefix) {
    auto store = open_store(where);  // its own connection, as another process would have
    for (int i = 0; i < 15; ++i)
      store->add(
          {stored(synthetic(prefix + std::to_string(i), std::hash<std::string>{}(prefix) + i))});
  };
  std::thread one(writer, "p"), two(writer, "q");
  one.join();
  two.join();
  EXPECT_EQ(open_store(where)->list().size(), 30u);
}

TEST_P(Store, AWriterHeldUpTooLongGetsALockedErrorAndTheStoreStaysIntact) {
  const std::string where = fresh_location();
  create_store(where, small_header())->add({stored(synthetic("a", 1))});
  {
    const WriteLock held(where);  // another client in the middle of a write transaction
    StoreOptions impatient;
    impatient.lock_timeout_seconds = 0.3;
    try {
      open_store(where, impatient)->add({stored(synthetic("b", 2))});
      ADD_FAILURE() << "wrote through another writer's lock";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("locked by another process"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(names(*open_store(where)), (std::vector<std::string>{"a"}));
}

INSTANTIATE_TEST_SUITE_P(Backends, Store, testing::Values("sqlite", "postgres"),
                         [](const auto& info) { return info.param; });

TEST(SqliteStore, NamesTheFileForMissingCorruptAndForeignFiles) {
  auto message = [](const std::string& path) {
    try {
      open_store(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = scratch_file("missing.db");
  EXPECT_NE(message(missing).find(missing + ": no such database"), std::string::npos);

  const std::string garbage = scratch_file("garbage.db");
  std::ofstream(garbage) << std::string(8192, 'x');
  EXPECT_NE(message(garbage).find("not a shapeprint database"), std::string::npos)
      << message(garbage);

  const std::string foreign = scratch_file("foreign.db");
  sqlite3* db = nullptr;
  sqlite3_open(foreign.c_str(), &db);
  sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_NE(message(foreign).find(foreign + ": not a shapeprint database"), std::string::npos)
      << message(foreign);
}

TEST(SqliteStore, RefusesAnotherSchemaVersionAndCorruptRows) {
  const std::string path = scratch_file("tampered.db");
  create_store(path, small_header())->add({stored(synthetic("a", 1))});
  auto exec = [&](const char* sql) {
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  };
  // The first winner's key, then a shingle centre, changed in the stored row: caught by the
  // checksum, naming the shape.
  for (const char* change : {"UPDATE shapes SET keys = x'0000' || substr(keys, 3)",
                             "UPDATE shapes SET locations = substr(locations, 1, 30) || x'ffff' || "
                             "substr(locations, 33)"}) {
    const std::string path_copy = scratch_file("tampered_copy.db");
    fs::remove(path_copy);
    fs::copy_file(path, path_copy);
    sqlite3* db = nullptr;
    sqlite3_open(path_copy.c_str(), &db);
    ASSERT_EQ(sqlite3_exec(db, change, nullptr, nullptr, nullptr), SQLITE_OK) << change;
    sqlite3_close(db);
    try {
      open_store(path_copy)->load({});
      FAIL() << "loaded a corrupt fingerprint after " << change;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("shape 'a'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(open_store(path)->load({}).size(), 1u);  // the untouched store still loads
  // A store of schema version 1 (whole .fp files) is named, with what to do, and left alone.
  exec("UPDATE shapeprint_header SET schema_version = 1");
  try {
    open_store(path);
    FAIL() << "opened schema version 1";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 1 is not read"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("db upgrade"), std::string::npos) << e.what();
  }
  exec("UPDATE shapeprint_header SET schema_version = 99");
  try {
    open_store(path);
    FAIL() << "opened schema version 99";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
}

TEST(SqliteStore, AnUpgradeThatFailsOnACorruptRowLeavesNoNewStore) {
  const std::string old_path = scratch_file("version1_corrupt.db");
  const std::string new_path = scratch_file("upgraded_corrupt.db");
  write_version_1_store(old_path, small_header(),
                        {stored(synthetic("a", 1)), stored(synthetic("bad", 2))});
  sqlite3* db = nullptr;
  sqlite3_open(old_path.c_str(), &db);
  ASSERT_EQ(sqlite3_exec(db,
                         "UPDATE shapes SET fingerprint = substr(fingerprint, 1, 200) || x'00' || "
                         "substr(fingerprint, 202) WHERE name = 'bad'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    upgrade_store(old_path, new_path, EntryForm::Compact);
    FAIL() << "upgraded a store with a corrupt row";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shape 'bad'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(new_path));
}

TEST(PostgresStore, UnreachableServerIsAClearError) {
  try {
    open_store("postgresql://nobody@127.0.0.1:1/none?connect_timeout=2");
    FAIL() << "connected to nothing";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot connect to the PostgreSQL server"),
              std::string::npos)
        << e.what();
  }
}
