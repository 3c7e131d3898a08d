// The shared-server backend: the same schema in a PostgreSQL database, through libpq. Adds take
// a SHARE ROW EXCLUSIVE lock on `shapes` inside their transaction, so concurrent writers queue.
#include <libpq-fe.h>

#include <algorithm>
#include <cctype>
#include <memory>

#include "backends.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE shapeprint_header(
  schema_version INTEGER NOT NULL, params BYTEA NOT NULL, normalization TEXT NOT NULL,
  lsh_bands INTEGER NOT NULL, lsh_rows INTEGER NOT NULL, lsh_threshold DOUBLE PRECISION NOT NULL,
  entries TEXT NOT NULL, created TEXT NOT NULL);
CREATE TABLE shapes(
  id BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY, name TEXT NOT NULL UNIQUE,
  source TEXT NOT NULL, label TEXT NOT NULL, shingles BIGINT NOT NULL,
  distinct_signatures BIGINT NOT NULL, area DOUBLE PRECISION NOT NULL, keys BYTEA NOT NULL,
  locations BYTEA NOT NULL, checksum BIGINT NOT NULL);
CREATE TABLE lsh_buckets(
  band SMALLINT NOT NULL, bucket INTEGER NOT NULL, shape BIGINT NOT NULL,
  PRIMARY KEY(band, bucket, shape));
)sql";

/// The location with any password replaced, fit for messages.
std::string displayed(const std::string& location) {
  std::string out = location;
  const std::size_t scheme = out.find("://");
  const std::size_t at = out.find('@');
  if (scheme != std::string::npos && at != std::string::npos) {
    const std::size_t colon = out.find(':', scheme + 3);
    if (colon != std::string::npos && colon < at) out.replace(colon + 1, at - colon - 1, "***");
  }
  const std::size_t password = out.find("password=");
  if (password != std::string::npos) {
    const std::size_t end = out.find(' ', password);
    out.replace(password + 9, (end == std::string::npos ? out.size() : end) - password - 9, "***");
  }
  return out;
}

using Result = std::unique_ptr<PGresult, decltype(&PQclear)>;

/// One query parameter: text, or binary bytes (bytea).
struct Param {
  std::string value;
  bool binary = false;
};
Param text(const std::string& v) { return {v, false}; }
Param text(long long v) { return {std::to_string(v), false}; }
Param bytes(const std::string& v) { return {v, true}; }

/// libpq's message (several lines, indented by tabs) as one line: blank runs become one space.
std::string one_line(const std::string& message) {
  std::string out;
  for (const char c : message) {
    const bool blank = std::isspace(static_cast<unsigned char>(c));
    if (!blank)
      out += c;
    else if (!out.empty() && out.back() != ' ')
      out += ' ';
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

class Connection {
 public:
  Connection(const std::string& location, const StoreOptions& options)
      : shown_(displayed(location)), pg_(PQconnectdb(location.c_str()), &PQfinish) {
    if (PQstatus(pg_.get()) != CONNECTION_OK) {
      throw StoreError(shown_, "cannot connect to the PostgreSQL server: " +
                                   one_line(PQerrorMessage(pg_.get())));
    }
    // The server's notices (such as "terminating connection" before a shutdown) would reach
    // stderr as extra lines; the error that follows them says what went wrong.
    PQsetNoticeProcessor(
        pg_.get(), [](void*, const char*) {}, nullptr);
    exec("SET client_min_messages = warning", {}, "cannot configure the session");
    run("SET lock_timeout = " +
            std::to_string(static_cast<long long>(1000 * options.lock_timeout_seconds)),
        "cannot configure the session");
  }
  const std::string& shown() const { return shown_; }

  Result exec(const std::string& sql, const std::vector<Param>& params, const std::string& doing) {
    std::vector<const char*> values;
    std::vector<int> lengths, formats;
    for (const Param& p : params) {
      values.push_back(p.value.data());
      lengths.push_back(static_cast<int>(p.value.size()));
      formats.push_back(p.binary ? 1 : 0);
    }
    Result r(PQexecParams(pg_.get(), sql.c_str(), static_cast<int>(params.size()), nullptr,
                          values.data(), lengths.data(), formats.data(), 0),
             &PQclear);
    check(r, doing);
    return r;
  }
  void run(const std::string& sql, const std::string& doing) {
    check(Result(PQexec(pg_.get(), sql.c_str()), &PQclear), doing);
  }
  bool has_store() {
    Result r = exec("SELECT to_regclass('shapeprint_header') IS NOT NULL", {}, "cannot inspect");
    return std::string(PQgetvalue(r.get(), 0, 0)) == "t";
  }

 private:
  void check(const Result& r, const std::string& doing) const {
    const ExecStatusType status = PQresultStatus(r.get());
    if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return;
    const char* state = PQresultErrorField(r.get(), PG_DIAG_SQLSTATE);
    if (state && std::string(state) == "55P03")  // lock_not_available
      throw StoreError(shown_, "database is locked by another process (" + doing + ")");
    // insufficient_privilege: say which grants a store needs, PostgreSQL only names the object.
    const std::string hint = state && std::string(state) == "42501"
                                 ? " (the grants a store's roles need: docs/database.md, "
                                   "\"PostgreSQL from nothing\")"
                                 : "";
    throw StoreError(shown_, doing + ": " + one_line(PQresultErrorMessage(r.get())) + hint);
  }

  std::string shown_;
  std::unique_ptr<PGconn, decltype(&PQfinish)> pg_;
};

/// BEGIN ... COMMIT, rolled back unless committed.
class Transaction {
 public:
  explicit Transaction(Connection& c) : c_(c) { c_.run("BEGIN", "cannot start a transaction"); }
  ~Transaction() {
    if (!done_) try {
        c_.run("ROLLBACK", "cannot roll back");
      } catch (...) {
      }
  }
  void commit() {
    c_.run("COMMIT", "cannot commit");
    done_ = true;
  }

 private:
  Connection& c_;
  bool done_ = false;
};

/// A PostgreSQL array literal, e.g. {1,2,3}.
template <class T>
std::string array_literal(const std::vector<T>& values) {
  std::string out = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += std::to_string(values[i]);
  }
  return out + "}";
}

/// The band numbers 0 .. b-1, to pair with a fingerprint's bucket keys.
std::vector<int> band_numbers(std::size_t bands) {
  std::vector<int> out(bands);
  for (std::size_t b = 0; b < bands; ++b) out[b] = static_cast<int>(b);
  return out;
}

std::string cell(const Result& r, int row, int column) {
  return std::string(PQgetvalue(r.get(), row, column), PQgetlength(r.get(), row, column));
}

std::string bytea_cell(const Result& r, int row, int column) {
  std::size_t length = 0;
  unsigned char* raw = PQunescapeBytea(
      reinterpret_cast<const unsigned char*>(PQgetvalue(r.get(), row, column)), &length);
  if (!raw) throw std::bad_alloc();
  std::string out(reinterpret_cast<const char*>(raw), length);
  PQfreemem(raw);
  return out;
}

class PostgresStore final : public FingerprintStore {
 public:
  PostgresStore(std::unique_ptr<Connection> c, StoreHeader header)
      : FingerprintStore(c->shown(), std::move(header)), c_(std::move(c)) {}

  void add(const std::vector<StoredShape>& shapes) override {
    for (const StoredShape& s : shapes) require_compatible(s.fingerprint);
    Transaction t(*c_);
    c_->run("LOCK TABLE shapes IN SHARE ROW EXCLUSIVE MODE", "cannot lock the shapes table");
    for (const StoredShape& s : shapes) {
      Result found = c_->exec("SELECT 1 FROM shapes WHERE name = $1", {text(s.record.name)},
                              "cannot read the database");
      if (PQntuples(found.get()) > 0)
        throw StoreError(location_, "shape '" + s.record.name +
                                        "' is already stored (remove it first, or rename the "
                                        "file); nothing was added");
      const EncodedShape row = encode_shape(*this, s.fingerprint);
      Result inserted = c_->exec(
          "INSERT INTO shapes(name, source, label, shingles, distinct_signatures, area, keys, "
          "locations, checksum) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9) RETURNING id",
          {text(s.record.name), text(s.record.source), text(s.record.label),
           text(static_cast<long long>(s.fingerprint.num_shingles)),
           text(static_cast<long long>(s.fingerprint.num_distinct)), area_text(s.fingerprint.area),
           bytes(row.keys), bytes(row.locations), text(row.checksum)},
          "cannot store shape '" + s.record.name + "'");
      const std::string id = cell(inserted, 0, 0);
      const std::vector<long long> buckets =
          bucket_columns(stored_keys(s.fingerprint), header_.lsh);
      c_->exec(
          "INSERT INTO lsh_buckets(band, bucket, shape) SELECT band, bucket, $3 FROM "
          "unnest($1::smallint[], $2::int[]) AS u(band, bucket) ON CONFLICT DO NOTHING",
          {text(array_literal(band_numbers(buckets.size()))), text(array_literal(buckets)),
           text(id)},
          "cannot index shape '" + s.record.name + "'");
    }
    t.commit();
  }

  void remove(const std::vector<std::string>& names) override {
    Transaction t(*c_);
    c_->run("LOCK TABLE shapes IN SHARE ROW EXCLUSIVE MODE", "cannot lock the shapes table");
    for (const std::string& name : names) {
      Result found =
          c_->exec("SELECT id, keys FROM shapes WHERE name = $1", {text(name)}, "cannot read");
      if (PQntuples(found.get()) == 0)
        throw StoreError(location_, "no shape named '" + name + "' is stored; nothing was removed");
      const std::string id = cell(found, 0, 0);
      // The index is keyed by bucket only: a shape's rows are found from its keys.
      const std::vector<long long> buckets =
          bucket_columns(decode_keys(bytea_cell(found, 0, 1), header_.params.m,
                                     location_ + ": shape '" + name + "'"),
                         header_.lsh);
      c_->exec(
          "DELETE FROM lsh_buckets l USING unnest($1::smallint[], $2::int[]) AS u(band, bucket) "
          "WHERE l.band = u.band AND l.bucket = u.bucket AND l.shape = $3",
          {text(array_literal(band_numbers(buckets.size()))), text(array_literal(buckets)),
           text(id)},
          "cannot remove " + name);
      c_->exec("DELETE FROM shapes WHERE id = $1", {text(id)}, "cannot remove " + name);
    }
    t.commit();
  }

  std::vector<ShapeRecord> list() override {
    Result r = c_->exec("SELECT id, name, source, label, shingles, area FROM shapes ORDER BY id",
                        {}, "cannot read the database");
    std::vector<ShapeRecord> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(record(r, i));
    return out;
  }

  std::vector<StoredShape> load(const std::vector<std::int64_t>& ids) override {
    const std::string columns =
        "SELECT id, name, source, label, shingles, area, distinct_signatures, keys, locations, "
        "checksum FROM shapes";
    std::vector<StoredShape> out;
    auto read_rows = [&](const Result& r) {
      for (int i = 0; i < PQntuples(r.get()); ++i) {
        StoredShape shape{record(r, i), {}};
        shape.fingerprint =
            decode_shape(header_, shape.record, std::stoll(cell(r, i, 6)), bytea_cell(r, i, 7),
                         bytea_cell(r, i, 8), std::stoll(cell(r, i, 9)), location_);
        out.push_back(std::move(shape));
      }
    };
    if (ids.empty()) {
      read_rows(c_->exec(columns + " ORDER BY id", {}, "cannot read the database"));
      return out;
    }
    for (std::int64_t id : ids)
      read_rows(c_->exec(columns + " WHERE id = $1", {text(static_cast<long long>(id))},
                         "cannot read the database"));
    return out;
  }

  PackedFingerprints load_keys(const std::vector<std::int64_t>& ids) override {
    PackedFingerprints packed(header_.params.m, kCompactKeyBits);
    const Result r = ids.empty()
                         ? c_->exec("SELECT id, name, keys FROM shapes ORDER BY id", {},
                                    "cannot read the database")
                         : c_->exec(
                               "SELECT id, name, keys FROM shapes WHERE id = ANY($1::bigint[]) "
                               "ORDER BY id",
                               {text(array_literal(ids))}, "cannot read the database");
    for (int i = 0; i < PQntuples(r.get()); ++i)
      packed.add(std::stoll(cell(r, i, 0)),
                 decode_keys(bytea_cell(r, i, 2), header_.params.m,
                             location_ + ": shape '" + cell(r, i, 1) + "'"));
    return packed;
  }

  std::vector<std::pair<std::int64_t, std::int64_t>> lsh_pairs() override {
    Result r = c_->exec(kLshSelfJoin, {}, "cannot read the LSH index");
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    for (int i = 0; i < PQntuples(r.get()); ++i)
      out.emplace_back(std::stoll(cell(r, i, 0)), std::stoll(cell(r, i, 1)));
    return out;
  }

  std::vector<std::int64_t> lsh_candidates(const std::vector<std::uint64_t>& keys) override {
    const std::vector<long long> buckets = bucket_columns(keys, header_.lsh);
    Result r = c_->exec(
        "SELECT DISTINCT l.shape FROM lsh_buckets l JOIN unnest($1::smallint[], $2::int[]) AS "
        "u(band, bucket) ON l.band = u.band AND l.bucket = u.bucket ORDER BY l.shape",
        {text(array_literal(band_numbers(buckets.size()))), text(array_literal(buckets))},
        "cannot read the LSH index");
    std::vector<std::int64_t> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) out.push_back(std::stoll(cell(r, i, 0)));
    return out;
  }

 private:
  static Param area_text(double area) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", area);
    return text(std::string(buffer));
  }
  static ShapeRecord record(const Result& r, int i) {
    return {std::stoll(cell(r, i, 0)),  cell(r, i, 1),           cell(r, i, 2), cell(r, i, 3),
            std::stoull(cell(r, i, 4)), std::stod(cell(r, i, 5))};
  }
  std::unique_ptr<Connection> c_;
};

StoreHeader read_header(Connection& c) {
  if (!c.has_store())
    throw StoreError(c.shown(),
                     "not a shapeprint database (no shapeprint_header table on the search path; "
                     "a role without USAGE on the store's schema does not see it either)");
  Result r = c.exec("SELECT * FROM shapeprint_header", {}, "cannot read the database header");
  if (PQntuples(r.get()) != 1)
    throw StoreError(
        c.shown(), "database has " + std::to_string(PQntuples(r.get())) + " header rows (corrupt)");
  // Version 1 had no entries column: its number is read first, to name it.
  const long long version = std::stoll(cell(r, 0, 0));
  if (version != kStoreSchemaVersion) decode_header(version, "", "", 0, 0, 0, "", c.shown());
  return decode_header(version, bytea_cell(r, 0, 1), cell(r, 0, 2), std::stoll(cell(r, 0, 3)),
                       std::stoll(cell(r, 0, 4)), std::stod(cell(r, 0, 5)), cell(r, 0, 6),
                       c.shown());
}

}  // namespace

std::unique_ptr<FingerprintStore> create_postgres_store(const std::string& location,
                                                        const StoreHeader& header,
                                                        const StoreOptions& options) {
  auto c = std::make_unique<Connection>(location, options);
  {
    Transaction t(*c);
    // Two creators racing on one database: the second waits here, then sees the first's tables.
    c->run("SELECT pg_advisory_xact_lock(7308626151397725556)", "cannot lock the database");
    if (c->has_store())
      throw StoreError(c->shown(), "already holds a shapeprint database; refusing to replace it");
    c->run(kSchema, "cannot create the tables");
    char threshold[40];
    std::snprintf(threshold, sizeof threshold, "%.17g", header.lsh_threshold);
    c->exec(
        "INSERT INTO shapeprint_header(schema_version, params, normalization, lsh_bands, "
        "lsh_rows, lsh_threshold, entries, created) VALUES ($1, $2, $3, $4, $5, $6, $7, "
        "to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"'))",
        {text(static_cast<long long>(header.schema_version)),
         bytes(encode_parameters(header.params)), text(to_string(header.normalization)),
         text(static_cast<long long>(header.lsh.bands)),
         text(static_cast<long long>(header.lsh.rows)), text(std::string(threshold)),
         text(to_string(header.entries))},
        "cannot write the header");
    t.commit();
  }
  return std::make_unique<PostgresStore>(std::move(c), header);
}

std::unique_ptr<FingerprintStore> open_postgres_store(const std::string& location,
                                                      const StoreOptions& options) {
  auto c = std::make_unique<Connection>(location, options);
  StoreHeader header = read_header(*c);
  return std::make_unique<PostgresStore>(std::move(c), std::move(header));
}

}  // namespace shapeprint
