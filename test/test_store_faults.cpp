// The shape database under faults: a `db add` killed in the middle of its transaction, the
// PostgreSQL server stopped in the middle of a batch, a full disk under SQLite, readers during
// writes. Each time a clear one-line error (or nothing), never part of a batch, and the next add
// works. docs/reliability.md lists what is and is not simulated.
#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "postgres_server.h"
#include "scratch.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "store_fixtures.h"

using namespace shapeprint;
using namespace shapeprint::fixtures;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

/// `prefix` followed by `n` (GCC 12 warns falsely about "literal" + std::to_string(n)).
std::string numbered(std::string prefix, long long n) { return prefix += std::to_string(n); }

constexpr int kBatch = 3000;  // .fp files per add: storing them takes a few hundred ms

/// kBatch synthetic fingerprints of the small store's parameters as .fp files in `dir`.
std::vector<std::string> write_batch(const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> paths;
  for (int i = 0; i < kBatch; ++i) {
    paths.push_back((dir / (numbered("shape_", i) + ".fp")).string());
    write_fingerprint(synthetic(numbered("shape_", i), 7000 + i), paths.back());
  }
  return paths;
}

/// What the add process may not do.
struct Restrictions {
  /// Files it writes stay below this size (SIGXFSZ ignored, so a write past it fails as on a
  /// full disk).
  rlim_t file_size_limit = RLIM_INFINITY;
  /// Runs as the unprivileged user `nobody` (when the tests run as root).
  bool as_nobody = false;
};

/// Starts the CLI with `args` (stderr into `err`, stdout into `out`); returns its pid.
pid_t start_cli(std::vector<std::string> args, const fs::path& err,
                const Restrictions& restrictions = {}, const fs::path& out = "/dev/null") {
  args.insert(args.begin(), SHAPEPRINT_CLI);
  if (restrictions.as_nobody && geteuid() == 0)
    args.insert(args.begin(), {"/usr/sbin/runuser", "-u", "nobody", "--"});
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(err.c_str(), "w", stderr) || !freopen(out.c_str(), "w", stdout)) _exit(126);
    const rlimit limit{restrictions.file_size_limit, restrictions.file_size_limit};
    signal(SIGXFSZ, SIG_IGN);
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(125);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Starts `shapeprint db add WHERE FILES -q -j 1` with stderr into `err`; returns its pid.
pid_t start_add(const std::string& where, const std::vector<std::string>& files,
                const fs::path& err, const Restrictions& restrictions = {}) {
  std::vector<std::string> args = {"db", "add", where};
  args.insert(args.end(), files.begin(), files.end());
  args.insert(args.end(), {"-q", "-j", "1"});
  return start_cli(args, err, restrictions);
}

/// Whether another connection is inside a write transaction of the store at `where`.
bool writer_active(const std::string& where) {
  if (is_server_location(where)) {
    PGconn* c = PQconnectdb(where.c_str());
    PGresult* r = PQexec(c,
                         "SELECT count(*) FROM pg_locks l JOIN pg_class t ON t.oid = l.relation "
                         "WHERE t.relname = 'shapes' AND l.mode = 'RowExclusiveLock' "
                         "AND l.pid <> pg_backend_pid()");
    const bool active =
        PQresultStatus(r) == PGRES_TUPLES_OK && std::string(PQgetvalue(r, 0, 0)) != "0";
    PQclear(r);
    PQfinish(c);
    return active;
  }
  sqlite3* db = nullptr;
  sqlite3_open_v2(where.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  const int rc = sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
  if (rc == SQLITE_OK) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  return rc == SQLITE_BUSY;
}

/// The store holds "before" (and, when `batch_too`, the whole batch), its index finds a stored
/// shape, and an SQLite file passes its integrity check.
void expect_intact(const std::string& where, bool batch_too) {
  auto store = open_store(where);
  const std::vector<ShapeRecord> records = store->list();
  ASSERT_EQ(records.size(), batch_too ? kBatch + 1u : 1u);
  const std::vector<StoredShape> shapes = store->load({records.back().id});
  const std::vector<std::uint64_t> keys = min_hash_keys(shapes[0].fingerprint);
  const std::vector<std::int64_t> candidates = store->lsh_candidates(keys);
  EXPECT_TRUE(std::find(candidates.begin(), candidates.end(), records.back().id) !=
              candidates.end());
  if (!is_server_location(where)) {
    sqlite3* db = nullptr;
    sqlite3_open(where.c_str(), &db);
    std::string verdict;
    sqlite3_exec(
        db, "PRAGMA integrity_check",
        [](void* out, int, char** values, char**) {
          *static_cast<std::string*>(out) += values[0];
          return 0;
        },
        &verdict, nullptr);
    sqlite3_close(db);
    EXPECT_EQ(verdict, "ok");
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs an add to the end; returns its exit status.
int add_to_the_end(const std::string& where, const std::vector<std::string>& files,
                   const fs::path& err) {
  int status = 0;
  waitpid(start_add(where, files, err), &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The add exited with the store's status (8, README "Exit status") and wrote one line naming the
/// store on stderr; returns it.
std::string expect_one_line_error(int status, const fs::path& err, const std::string& where) {
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 8) << "status " << status;
  const std::string message = read_text(err);
  std::printf("%s", message.c_str());
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << testing::PrintToString(message);
  EXPECT_TRUE(message.starts_with("shapeprint: error: " + where + ": ")) << message;
  return message;
}

class StoreFaults : public testing::TestWithParam<std::string> {
 protected:
  std::string fresh_location() {
    if (GetParam() == "sqlite")
      return (scratch_dir() / (numbered("faults_", ++count_) + ".db")).string();
    return PostgresServer::instance().create_database();
  }
  int count_ = 0;
};

}  // namespace

TEST_P(StoreFaults, AnAddKilledInItsTransactionStoresNothingAndTheNextAddWorks) {
  const std::vector<std::string> files = write_batch(scratch_dir() / "batch");
  const fs::path err = scratch_dir() / "add.err";
  int mid_transaction = 0;
  std::string where;
  for (int k = 0; k < 4; ++k) {
    where = fresh_location();
    create_store(where, small_header())->add({stored(synthetic("before", 1))});
    const pid_t pid = start_add(where, files, err);
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (writer_active(where)) {
        std::this_thread::sleep_for(k * 40ms);  // 0 to 120 ms into the transaction
        mid_transaction += writer_active(where);
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(1ms);
    }
    SCOPED_TRACE(numbered("kill ", k));
    // All or nothing: a kill just after the commit leaves the whole batch.
    const std::size_t stored_now = open_store(where)->list().size();
    expect_intact(where, stored_now > 1);
  }
  std::printf("of 4 kills, %d landed inside the add's transaction\n", mid_transaction);
  EXPECT_GT(mid_transaction, 0);
  // The store of the last kill takes the batch afterwards.
  if (open_store(where)->list().size() == 1) {
    ASSERT_EQ(add_to_the_end(where, files, err), 0) << read_text(err);
    expect_intact(where, true);
  }
}

TEST_P(StoreFaults, ReadersDuringWritesSeeWholeBatchesAndNeverFail) {
  const std::string where = fresh_location();
  create_store(where, small_header());
  constexpr int kBatches = 12, kPerBatch = 25;
  std::atomic<bool> writing = true;
  std::atomic<int> reads = 0, torn = 0, failures = 0;
  std::string first_failure;
  std::mutex failure_lock;
  auto reader = [&] {
    try {
      auto store = open_store(where);  // its own connection, as another process would have
      while (writing) {
        const std::vector<ShapeRecord> records = store->list();
        if (records.size() % kPerBatch != 0) ++torn;
        if (!records.empty()) {
          const std::vector<StoredShape> shapes =
              store->load({records.front().id, records.back().id});
          if (shapes.size() != 2 || shapes[1].record.name != records.back().name) ++torn;
          const auto candidates = store->lsh_candidates(min_hash_keys(shapes[1].fingerprint));
          if (std::find(candidates.begin(), candidates.end(), records.back().id) ==
              candidates.end())
            ++torn;
        }
        ++reads;
      }
    } catch (const std::exception& e) {
      ++failures;
      const std::lock_guard<std::mutex> hold(failure_lock);
      first_failure = e.what();
    }
  };
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) readers.emplace_back(reader);
  {
    auto store = open_store(where);
    for (int b = 0; b < kBatches; ++b) {
      std::vector<StoredShape> batch;
      for (int i = 0; i < kPerBatch; ++i) {
        const int n = b * kPerBatch + i;
        batch.push_back(stored(synthetic(numbered("s", n), 100 + n)));
      }
      store->add(batch);
    }
  }
  writing = false;
  for (std::thread& t : readers) t.join();
  std::printf("%d reads during %d batches\n", reads.load(), kBatches);
  EXPECT_EQ(failures, 0) << first_failure;
  EXPECT_EQ(torn, 0);
  EXPECT_GT(reads, kBatches);
  EXPECT_EQ(open_store(where)->list().size(), static_cast<std::size_t>(kBatches * kPerBatch));
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreFaults, testing::Values("sqlite", "postgres"),
                         [](const auto& info) { return info.param; });

TEST(PostgresStoreFaults, AServerStoppedMidBatchIsAClearErrorLosesNothingAndWorksWhenBack) {
  // A server of its own, so that stopping it disturbs no other test.
  std::string run_as;
  int port = 0;
  const std::string dir = start_server_in_new_folder(run_as, port);
  struct Cleanup {
    std::string dir, run_as;
    ~Cleanup() { stop_server(dir, run_as); }
  } cleanup{dir, run_as};
  PGconn* admin = PQconnectdb((server_uri(port) + "postgres").c_str());
  PQclear(PQexec(admin, "CREATE DATABASE faults"));
  PQfinish(admin);
  const std::string where = server_uri(port) + "faults";
  create_store(where, small_header())->add({stored(synthetic("before", 1))});

  const std::vector<std::string> files = write_batch(scratch_dir() / "batch");
  const fs::path err = scratch_dir() / "add.err";
  const pid_t pid = start_add(where, files, err);
  int status = 0;
  bool halted_mid_batch = false;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (writer_active(where)) {
      halt_server(dir, run_as);
      halted_mid_batch = true;
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(halted_mid_batch) << "the add ended before its transaction was seen";
  expect_one_line_error(status, err, where);

  restart_server(dir, run_as, port);
  expect_intact(where, false);
  ASSERT_EQ(add_to_the_end(where, files, err), 0) << read_text(err);
  expect_intact(where, true);
}

TEST(SqliteStoreFaults, AFullDiskIsAClearErrorAndLosesNothing) {
  // RLIMIT_FSIZE stands for a full disk: writes past it fail with EFBIG, as they fail with ENOSPC
  // on a full file system.
  const std::string where = (scratch_dir() / "full.db").string();
  create_store(where, small_header())->add({stored(synthetic("before", 1))});
  const std::vector<std::string> files = write_batch(scratch_dir() / "batch");
  const fs::path err = scratch_dir() / "add.err";
  // The batch needs about 40 MB of write-ahead log; 1 MB more than the store holds is too little.
  const rlim_t limit = fs::file_size(where) + (1 << 20);
  int status = 0;
  waitpid(start_add(where, files, err, {.file_size_limit = limit}), &status, 0);
  const std::string message = expect_one_line_error(status, err, where);
  EXPECT_NE(message.find("(File too large)"), std::string::npos) << "the system's reason";
  expect_intact(where, false);
  ASSERT_EQ(add_to_the_end(where, files, err), 0) << read_text(err);
  expect_intact(where, true);
}

TEST(SqliteStoreFaults, AReadOnlyStoreCanBeQueriedAndAnAddIsAClearErrorThatLosesNothing) {
  // Root writes through file permissions, so as root the add runs as `nobody` on a store (and
  // folder) it may read but not write; otherwise both are made read-only.
  const fs::path dir = scratch_dir();
  const std::string where = (dir / "read_only.db").string();
  create_store(where, small_header())->add({stored(synthetic("before", 1))});
  const std::vector<std::string> files = write_batch(dir / "batch");
  const fs::path err = dir / "add.err";
  using fs::perms;
  const perms read_only = perms::owner_read | perms::group_read | perms::others_read;
  const bool root = geteuid() == 0;
  fs::permissions(dir, read_only | perms::owner_exec | perms::group_exec | perms::others_exec |
                           (root ? perms::owner_write : perms::none));
  if (!root) fs::permissions(where, read_only);
  int status = 0;
  waitpid(start_add(where, files, err, {.as_nobody = true}), &status, 0);
  // Reading needs no write access: list and query work, though SQLite cannot create its log.
  const fs::path listed = dir / "list.out", answer = dir / "query.out";
  int list_status = 0, query_status = 0;
  waitpid(start_cli({"db", "list", where}, dir / "list.err", {.as_nobody = true}, listed),
          &list_status, 0);
  waitpid(start_cli({"db", "query", where, files[0], "--top", "1"}, dir / "query.err",
                    {.as_nobody = true}, answer),
          &query_status, 0);
  fs::permissions(dir, perms::owner_all);
  fs::permissions(where, read_only | perms::owner_write);
  const std::string message = expect_one_line_error(status, err, where);
  EXPECT_NE(message.find("is read-only for this user"), std::string::npos) << message;
  EXPECT_EQ(list_status, 0) << read_text(dir / "list.err");
  EXPECT_EQ(read_text(listed).rfind("before\t", 0), 0u) << read_text(listed);
  EXPECT_EQ(query_status, 0) << read_text(dir / "query.err");
  EXPECT_NE(read_text(answer).find("before"), std::string::npos) << read_text(answer);
  expect_intact(where, false);
  ASSERT_EQ(add_to_the_end(where, files, err), 0) << read_text(err);
  expect_intact(where, true);
}
