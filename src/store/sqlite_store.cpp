// The embedded backend: one SQLite file in WAL mode. Every change runs in a BEGIN IMMEDIATE
// transaction, so a failed or interrupted batch leaves the file as it was and a second writer
// waits (busy timeout) instead of failing.
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "backends.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE shapeprint_header(
  schema_version INTEGER NOT NULL, params BLOB NOT NULL, normalization TEXT NOT NULL,
  lsh_bands INTEGER NOT NULL, lsh_rows INTEGER NOT NULL, lsh_threshold REAL NOT NULL,
  entries TEXT NOT NULL, created TEXT NOT NULL);
CREATE TABLE shapes(
  id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, source TEXT NOT NULL, label TEXT NOT NULL,
  shingles INTEGER NOT NULL, distinct_signatures INTEGER NOT NULL, area REAL NOT NULL,
  keys BLOB NOT NULL, locations BLOB NOT NULL, checksum INTEGER NOT NULL);
CREATE TABLE lsh_buckets(
  band INTEGER NOT NULL, bucket INTEGER NOT NULL, shape INTEGER NOT NULL,
  PRIMARY KEY(band, bucket, shape)) WITHOUT ROWID;
)sql";

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buffer;
}

class Connection {
 public:
  /// Opens `location` (a path, or a URI with SQLITE_OPEN_URI); messages name `path`.
  Connection(const std::string& location, int flags, const StoreOptions& options,
             const std::string& path = {})
      : path_(path.empty() ? location : path) {
    if (sqlite3_open_v2(location.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw StoreError(path_, "cannot open the database: " + message);
    }
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, static_cast<int>(1000 * options.lock_timeout_seconds));
  }
  ~Connection() { sqlite3_close(db_); }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(int code, const std::string& doing) const {
    const int primary = code & 0xff;
    std::string what = sqlite3_errmsg(db_);
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT)
      throw StoreError(path_, "not a shapeprint database, or corrupt (" + what + ")");
    if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED)
      throw StoreError(path_, "database is locked by another process (" + what + ")");
    // The operating system's reason says more than "disk I/O error" (a full disk, a file size
    // limit, a read-only file system).
    if (primary == SQLITE_IOERR || primary == SQLITE_FULL || primary == SQLITE_CANTOPEN ||
        primary == SQLITE_READONLY)
      if (const int error = sqlite3_system_errno(db_); error != 0)
        what += std::string(" (") + std::strerror(error) + ")";
    throw StoreError(path_, doing + ": " + what);
  }

  void exec(const std::string& sql, const std::string& doing) const {
    const int code = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
    if (code != SQLITE_OK) fail(code, doing);
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Connection& c, const char* sql) : c_(c) {
    const int code = sqlite3_prepare_v2(c.get(), sql, -1, &s_, nullptr);
    if (code != SQLITE_OK) {
      const std::string what = sqlite3_errmsg(c.get());
      if (what.find("no such table") != std::string::npos)
        throw StoreError(c.path(), "not a shapeprint database (" + what + ")");
      c.fail(code, "cannot read the database");
    }
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, long long v) { return check(sqlite3_bind_int64(s_, i, v)); }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Statement& bind(int i, const std::string& v) {
    return check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Statement& bind_blob(int i, const std::string& v) {
    return check(sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  /// True while rows come; `doing` names the operation in an error.
  bool step(const std::string& doing) {
    const int code = sqlite3_step(s_);
    if (code == SQLITE_ROW) return true;
    if (code == SQLITE_DONE) return false;
    c_.fail(code, doing);
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  long long integer(int i) const { return sqlite3_column_int64(s_, i); }
  double real(int i) const { return sqlite3_column_double(s_, i); }
  std::string text(int i) const {
    const void* p = sqlite3_column_blob(s_, i);
    return p ? std::string(static_cast<const char*>(p), sqlite3_column_bytes(s_, i)) : "";
  }

 private:
  Statement& check(int code) {
    if (code != SQLITE_OK) c_.fail(code, "cannot bind a value");
    return *this;
  }
  const Connection& c_;
  sqlite3_stmt* s_ = nullptr;
};

/// BEGIN IMMEDIATE ... COMMIT, rolled back unless committed.
class Transaction {
 public:
  explicit Transaction(const Connection& c) : c_(c) { c_.exec("BEGIN IMMEDIATE", "cannot lock"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(c_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    c_.exec("COMMIT", "cannot commit");
    done_ = true;
  }

 private:
  const Connection& c_;
  bool done_ = false;
};

StoreHeader read_header(const Connection& c) {
  Statement s(c, "SELECT * FROM shapeprint_header");
  if (!s.step("cannot read the database header"))
    throw StoreError(c.path(), "database header is missing (not a shapeprint database)");
  // Version 1 had no entries column: its number is read first, to name it.
  if (s.integer(0) != kStoreSchemaVersion)
    decode_header(s.integer(0), "", "", 0, 0, 0, "", c.path());
  StoreHeader h = decode_header(s.integer(0), s.text(1), s.text(2), s.integer(3), s.integer(4),
                                s.real(5), s.text(6), c.path());
  if (s.step("cannot read the database header"))
    throw StoreError(c.path(), "database has several headers (corrupt)");
  return h;
}

class SqliteStore final : public FingerprintStore {
 public:
  SqliteStore(std::unique_ptr<Connection> c, StoreHeader header)
      : FingerprintStore(c->path(), std::move(header)), c_(std::move(c)) {}

  void require_writable() const override {
    if (sqlite3_db_readonly(c_->get(), "main") == 1)
      throw StoreError(location(),
                       "is read-only for this user (the file or its folder cannot be written); "
                       "nothing was changed");
  }

  void add(const std::vector<StoredShape>& shapes) override {
    require_writable();
    for (const StoredShape& s : shapes) require_compatible(s.fingerprint);
    Transaction t(*c_);
    Statement insert(*c_,
                     "INSERT INTO shapes(name, source, label, shingles, distinct_signatures, area, "
                     "keys, locations, checksum) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Statement bucket(*c_,
                     "INSERT OR IGNORE INTO lsh_buckets(band, bucket, shape) VALUES (?, ?, ?)");
    Statement exists(*c_, "SELECT 1 FROM shapes WHERE name = ?");
    struct BucketRow {
      long long band, bucket, shape;
      auto operator<=>(const BucketRow&) const = default;
    };
    std::vector<BucketRow> rows;
    rows.reserve(shapes.size() * static_cast<std::size_t>(header_.lsh.bands));
    for (const StoredShape& s : shapes) {
      exists.reset();
      exists.bind(1, s.record.name);
      if (exists.step("cannot read the database"))
        throw StoreError(location_, "shape '" + s.record.name +
                                        "' is already stored (remove it first, or rename the "
                                        "file); nothing was added");
      const EncodedShape row = encode_shape(*this, s.fingerprint);
      insert.reset();
      insert.bind(1, s.record.name)
          .bind(2, s.record.source)
          .bind(3, s.record.label)
          .bind(4, static_cast<long long>(s.fingerprint.num_shingles))
          .bind(5, static_cast<long long>(s.fingerprint.num_distinct))
          .bind(6, s.fingerprint.area)
          .bind_blob(7, row.keys)
          .bind_blob(8, row.locations)
          .bind(9, row.checksum);
      insert.step("cannot store shape '" + s.record.name + "'");
      const long long id = sqlite3_last_insert_rowid(c_->get());
      const std::vector<long long> buckets = bucket_columns(row.key_values, header_.lsh);
      for (std::size_t b = 0; b < buckets.size(); ++b)
        rows.push_back({static_cast<long long>(b), buckets[b], id});
    }
    // In the index's order: the batch's rows then go into the B-tree's pages one after another
    // rather than each to a random page.
    std::sort(rows.begin(), rows.end());
    for (const BucketRow& r : rows) {
      bucket.reset();
      bucket.bind(1, r.band).bind(2, r.bucket).bind(3, r.shape);
      bucket.step("cannot index the shapes");
    }
    t.commit();
  }

  void remove(const std::vector<std::string>& names) override {
    require_writable();
    Transaction t(*c_);
    Statement find(*c_, "SELECT id, keys FROM shapes WHERE name = ?");
    // The index is keyed by bucket only: a shape's rows are found from its keys.
    Statement drop_bucket(*c_,
                          "DELETE FROM lsh_buckets WHERE band = ? AND bucket = ? AND shape = ?");
    Statement drop_shape(*c_, "DELETE FROM shapes WHERE id = ?");
    for (const std::string& name : names) {
      find.reset();
      find.bind(1, name);
      if (!find.step("cannot read the database"))
        throw StoreError(location_, "no shape named '" + name + "' is stored; nothing was removed");
      const long long id = find.integer(0);
      const std::vector<long long> buckets = bucket_columns(
          decode_keys(find.text(1), header_.params.m, location_ + ": shape '" + name + "'"),
          header_.lsh);
      for (std::size_t b = 0; b < buckets.size(); ++b) {
        drop_bucket.reset();
        drop_bucket.bind(1, static_cast<long long>(b)).bind(2, buckets[b]).bind(3, id);
        drop_bucket.step("cannot remove '" + name + "'");
      }
      drop_shape.reset();
      drop_shape.bind(1, id).step("cannot remove '" + name + "'");
    }
    t.commit();
  }

  std::vector<ShapeRecord> list() override {
    Statement s(*c_, "SELECT id, name, source, label, shingles, area FROM shapes ORDER BY id");
    std::vector<ShapeRecord> out;
    while (s.step("cannot read the database")) out.push_back(record(s));
    return out;
  }

  std::vector<StoredShape> load(const std::vector<std::int64_t>& ids) override {
    std::vector<StoredShape> out;
    const char* columns =
        "SELECT id, name, source, label, shingles, area, distinct_signatures, keys, locations, "
        "checksum FROM shapes";
    auto read_rows = [&](Statement& s) {
      while (s.step("cannot read the database")) {
        StoredShape shape{record(s), {}};
        shape.fingerprint = decode_shape(header_, shape.record, s.integer(6), s.text(7), s.text(8),
                                         s.integer(9), location_);
        out.push_back(std::move(shape));
      }
    };
    if (ids.empty()) {
      Statement s(*c_, (std::string(columns) + " ORDER BY id").c_str());
      read_rows(s);
      return out;
    }
    Statement s(*c_, (std::string(columns) + " WHERE id = ?").c_str());
    for (std::int64_t id : ids) {
      s.reset();
      s.bind(1, static_cast<long long>(id));
      read_rows(s);
    }
    return out;
  }

  PackedFingerprints load_keys(const std::vector<std::int64_t>& ids) override {
    PackedFingerprints packed(header_.params.m, kCompactKeyBits);
    auto read_rows = [&](Statement& s) {
      while (s.step("cannot read the database"))
        packed.add(s.integer(0), decode_keys(s.text(2), header_.params.m,
                                             location_ + ": shape '" + s.text(1) + "'"));
    };
    if (ids.empty()) {
      Statement s(*c_, "SELECT id, name, keys FROM shapes ORDER BY id");
      read_rows(s);
      return packed;
    }
    Statement s(*c_, "SELECT id, name, keys FROM shapes WHERE id = ?");
    for (std::int64_t id : ids) {
      s.reset();
      s.bind(1, static_cast<long long>(id));
      read_rows(s);
    }
    return packed;
  }

  std::vector<std::pair<std::int64_t, std::int64_t>> lsh_pairs() override {
    Statement s(*c_, kLshSelfJoin);
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    while (s.step("cannot read the LSH index")) out.emplace_back(s.integer(0), s.integer(1));
    return out;
  }

  std::vector<std::int64_t> lsh_candidates(const std::vector<std::uint64_t>& keys) override {
    Statement s(*c_, "SELECT shape FROM lsh_buckets WHERE band = ? AND bucket = ?");
    const std::vector<long long> buckets = bucket_columns(keys, header_.lsh);
    std::vector<std::int64_t> out;
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      s.reset();
      s.bind(1, static_cast<long long>(b)).bind(2, buckets[b]);
      while (s.step("cannot read the LSH index")) out.push_back(s.integer(0));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

 private:
  static ShapeRecord record(const Statement& s) {
    return {s.integer(0), s.text(1), s.text(2), s.text(3), static_cast<std::uint64_t>(s.integer(4)),
            s.real(5)};
  }
  std::unique_ptr<Connection> c_;
};

/// Whether this process may change the store: the file and the folder SQLite keeps its
/// write-ahead log in are both writable.
bool writable(const std::string& path) {
  const std::string folder = std::filesystem::absolute(path).parent_path().string();
  return access(path.c_str(), W_OK) == 0 && access(folder.c_str(), W_OK) == 0;
}

/// How to read a store this process cannot write (read-only media, another user's archive).
/// SQLite needs to create the log's index to read a WAL database in the usual way; with no log
/// left (no writer has it open) the file is complete and is opened as immutable; with one,
/// read-only through the index its writer keeps.
std::string read_only_uri(const std::string& path) {
  std::string uri = "file:";
  for (const char ch : std::filesystem::absolute(path).string()) {
    if (ch == '%' || ch == '?' || ch == '#') {
      static const char* const hex = "0123456789ABCDEF";
      const auto byte = static_cast<unsigned char>(ch);
      uri += '%', uri += hex[byte >> 4], uri += hex[byte & 15];
    } else {
      uri += ch;
    }
  }
  std::error_code ec;
  return uri + (std::filesystem::exists(path + "-wal", ec) ? "?mode=ro" : "?immutable=1");
}

void use_wal(const Connection& c) {
  c.exec("PRAGMA journal_mode = WAL", "cannot switch to WAL mode");
  c.exec("PRAGMA foreign_keys = ON", "cannot enable foreign keys");
}

}  // namespace

std::unique_ptr<FingerprintStore> create_sqlite_store(const std::string& path,
                                                      const StoreHeader& header,
                                                      const StoreOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec))
    throw StoreError(path, "already exists; refusing to replace it (remove it yourself first)");
  try {
    auto c =
        std::make_unique<Connection>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, options);
    // Before the first table: a compact row (11 kB) then wastes least in its overflow pages and
    // a keys-only row (2 kB) least in its leaf (docs/performance.md, "Bytes per stored shape").
    c->exec("PRAGMA page_size = 2048", "cannot set the page size");
    use_wal(*c);
    {
      Transaction t(*c);
      c->exec(kSchema, "cannot create the tables");
      Statement s(*c,
                  "INSERT INTO shapeprint_header(schema_version, params, normalization, "
                  "lsh_bands, lsh_rows, lsh_threshold, entries, created) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
      s.bind(1, static_cast<long long>(header.schema_version))
          .bind_blob(2, encode_parameters(header.params))
          .bind(3, to_string(header.normalization))
          .bind(4, static_cast<long long>(header.lsh.bands))
          .bind(5, static_cast<long long>(header.lsh.rows))
          .bind(6, header.lsh_threshold)
          .bind(7, to_string(header.entries))
          .bind(8, utc_now());
      s.step("cannot write the header");
      t.commit();
    }
    return std::make_unique<SqliteStore>(std::move(c), header);
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, ec);
    throw;
  }
}

void read_sqlite_version_1(const std::string& path, const Version1Header& on_header,
                           const Version1Batch& on_batch) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw StoreError(path, "no such database");
  Connection c(read_only_uri(path), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, StoreOptions{}, path);
  Statement h(c,
              "SELECT schema_version, params, normalization, lsh_bands, lsh_rows, lsh_threshold "
              "FROM shapeprint_header");
  if (!h.step("cannot read the database header"))
    throw StoreError(path, "database header is missing (not a shapeprint database)");
  if (h.integer(0) != 1)
    throw StoreError(path, "is a store of schema version " + std::to_string(h.integer(0)) +
                               ", not 1: there is nothing to upgrade");
  const StoreHeader header =
      decode_header_fields(h.text(1), h.text(2), h.integer(3), h.integer(4), h.real(5), path);
  Statement count(c, "SELECT count(*) FROM shapes");
  count.step("cannot read the database");
  on_header(header, static_cast<std::size_t>(count.integer(0)));
  Statement rows(c, "SELECT name, source, label, fingerprint FROM shapes ORDER BY id");
  std::vector<StoredShape> batch;
  while (rows.step("cannot read the database")) {
    StoredShape s;
    s.record.name = rows.text(0);
    s.record.source = rows.text(1);
    s.record.label = rows.text(2);
    s.fingerprint = decode_version_1_fingerprint(rows.text(3), path, s.record.name);
    batch.push_back(std::move(s));
    if (batch.size() == kVersion1Batch) on_batch(std::move(batch)), batch.clear();
  }
  if (!batch.empty()) on_batch(std::move(batch));
}

std::unique_ptr<FingerprintStore> open_sqlite_store(const std::string& path,
                                                    const StoreOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw StoreError(path, "no such database (create one with: shapeprint db init " + path + ")");
  std::unique_ptr<Connection> c;
  if (!writable(path)) {
    c = std::make_unique<Connection>(read_only_uri(path), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI,
                                     options, path);
  } else {
    c = std::make_unique<Connection>(path, SQLITE_OPEN_READWRITE, options);
    use_wal(*c);
  }
  StoreHeader header = read_header(*c);
  return std::make_unique<SqliteStore>(std::move(c), std::move(header));
}

}  // namespace shapeprint
