#include "version_1_store.h"

#include <libpq-fe.h>
#include <sqlite3.h>

#include <bit>
#include <stdexcept>

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/retrieval/lsh_bands.h"
#include "shapeprint/retrieval/packed_fingerprints.h"

namespace shapeprint::fixtures {
namespace {

constexpr const char* kHeaderTable =
    "CREATE TABLE shapeprint_header(schema_version INTEGER NOT NULL, params %s NOT NULL, "
    "normalization TEXT NOT NULL, lsh_bands INTEGER NOT NULL, lsh_rows INTEGER NOT NULL, "
    "lsh_threshold %s NOT NULL, created TEXT NOT NULL);";

std::string keys_bytes(const Fingerprint& f) {
  std::string out;
  for (std::uint64_t k : min_hash_keys(f))
    for (int b = 0; b < 8; ++b) out += static_cast<char>((k >> (8 * b)) & 0xff);
  return out;
}

std::string format(const char* pattern, const char* blob, const char* real) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, pattern, blob, real);
  return buffer;
}

void write_sqlite(const std::string& path, const StoreHeader& h,
                  const std::vector<StoredShape>& shapes) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  auto exec = [&](const std::string& sql) {
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
      throw std::runtime_error(path + ": " + sqlite3_errmsg(db));
  };
  exec("PRAGMA journal_mode = WAL");
  exec(format(kHeaderTable, "BLOB", "REAL"));
  exec(
      "CREATE TABLE shapes(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, source TEXT NOT "
      "NULL, label TEXT NOT NULL, shingles INTEGER NOT NULL, area REAL NOT NULL, keys BLOB NOT "
      "NULL, fingerprint BLOB NOT NULL);"
      "CREATE TABLE lsh_buckets(band INTEGER NOT NULL, bucket INTEGER NOT NULL, shape INTEGER "
      "NOT NULL REFERENCES shapes(id), PRIMARY KEY(band, bucket, shape)) WITHOUT ROWID;"
      "CREATE INDEX lsh_buckets_by_shape ON lsh_buckets(shape); BEGIN");
  sqlite3_stmt *header = nullptr, *shape = nullptr, *bucket = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO shapeprint_header VALUES (1, ?, ?, ?, ?, ?, 'then')", -1,
                     &header, nullptr);
  const std::string params = encode_parameters(h.params),
                    normalization = to_string(h.normalization);
  sqlite3_bind_blob(header, 1, params.data(), static_cast<int>(params.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(header, 2, normalization.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(header, 3, h.lsh.bands);
  sqlite3_bind_int(header, 4, h.lsh.rows);
  sqlite3_bind_double(header, 5, h.lsh_threshold);
  sqlite3_step(header);
  sqlite3_finalize(header);
  sqlite3_prepare_v2(db, "INSERT INTO shapes VALUES (?, ?, ?, ?, ?, ?, ?, ?)", -1, &shape, nullptr);
  sqlite3_prepare_v2(db, "INSERT OR IGNORE INTO lsh_buckets VALUES (?, ?, ?)", -1, &bucket,
                     nullptr);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const StoredShape& s = shapes[i];
    const std::string keys = keys_bytes(s.fingerprint), fp = encode_fingerprint({s.fingerprint});
    sqlite3_bind_int64(shape, 1, static_cast<long long>(i + 1));
    sqlite3_bind_text(shape, 2, s.record.name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(shape, 3, s.record.source.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(shape, 4, s.record.label.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(shape, 5, static_cast<long long>(s.fingerprint.num_shingles));
    sqlite3_bind_double(shape, 6, s.fingerprint.area);
    sqlite3_bind_blob(shape, 7, keys.data(), static_cast<int>(keys.size()), SQLITE_TRANSIENT);
    sqlite3_bind_blob(shape, 8, fp.data(), static_cast<int>(fp.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(shape) != SQLITE_DONE)
      throw std::runtime_error(path + ": " + sqlite3_errmsg(db));
    sqlite3_reset(shape);
    const std::vector<std::uint64_t> buckets = band_keys(min_hash_keys(s.fingerprint), h.lsh);
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      sqlite3_bind_int64(bucket, 1, static_cast<long long>(b));
      sqlite3_bind_int64(bucket, 2, std::bit_cast<long long>(buckets[b]));
      sqlite3_bind_int64(bucket, 3, static_cast<long long>(i + 1));
      sqlite3_step(bucket);
      sqlite3_reset(bucket);
    }
  }
  sqlite3_finalize(shape);
  sqlite3_finalize(bucket);
  exec("COMMIT");
  sqlite3_close(db);
}

void write_postgres(const std::string& uri, const StoreHeader& h,
                    const std::vector<StoredShape>& shapes) {
  PGconn* c = PQconnectdb(uri.c_str());
  auto exec = [&](const std::string& sql, std::vector<std::string> values = {},
                  std::vector<int> binary = {}) {
    std::vector<const char*> v;
    std::vector<int> lengths;
    for (const std::string& x : values)
      v.push_back(x.data()), lengths.push_back(static_cast<int>(x.size()));
    binary.resize(values.size(), 0);
    PGresult* r = PQexecParams(c, sql.c_str(), static_cast<int>(values.size()), nullptr, v.data(),
                               lengths.data(), binary.data(), 0);
    const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK;
    PQclear(r);
    if (!ok) throw std::runtime_error(uri + ": " + PQerrorMessage(c));
  };
  exec(format(kHeaderTable, "BYTEA", "DOUBLE PRECISION"));
  exec(
      "CREATE TABLE shapes(id BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY, name TEXT NOT NULL "
      "UNIQUE, source TEXT NOT NULL, label TEXT NOT NULL, shingles BIGINT NOT NULL, area DOUBLE "
      "PRECISION NOT NULL, keys BYTEA NOT NULL, fingerprint BYTEA NOT NULL)");
  exec(
      "CREATE TABLE lsh_buckets(band INTEGER NOT NULL, bucket BIGINT NOT NULL, shape BIGINT NOT "
      "NULL REFERENCES shapes(id), PRIMARY KEY(band, bucket, shape))");
  exec("INSERT INTO shapeprint_header VALUES (1, $1, $2, $3, $4, $5, 'then')",
       {encode_parameters(h.params), to_string(h.normalization), std::to_string(h.lsh.bands),
        std::to_string(h.lsh.rows), std::to_string(h.lsh_threshold)},
       {1, 0, 0, 0, 0});
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const StoredShape& s = shapes[i];
    char area[40];
    std::snprintf(area, sizeof area, "%.17g", s.fingerprint.area);
    exec(
        "INSERT INTO shapes(name, source, label, shingles, area, keys, fingerprint) VALUES ($1, "
        "$2, $3, $4, $5, $6, $7)",
        {s.record.name, s.record.source, s.record.label, std::to_string(s.fingerprint.num_shingles),
         area, keys_bytes(s.fingerprint), encode_fingerprint({s.fingerprint})},
        {0, 0, 0, 0, 0, 1, 1});
    const std::vector<std::uint64_t> buckets = band_keys(min_hash_keys(s.fingerprint), h.lsh);
    for (std::size_t b = 0; b < buckets.size(); ++b)
      exec("INSERT INTO lsh_buckets VALUES ($1, $2, $3) ON CONFLICT DO NOTHING",
           {std::to_string(b), std::to_string(std::bit_cast<long long>(buckets[b])),
            std::to_string(i + 1)});
  }
  PQfinish(c);
}

}  // namespace

void write_version_1_store(const std::string& location, const StoreHeader& header,
                           const std::vector<StoredShape>& shapes) {
  if (is_server_location(location))
    write_postgres(location, header, shapes);
  else
    write_sqlite(location, header, shapes);
}

}  // namespace shapeprint::fixtures
