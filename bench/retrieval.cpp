// Database retrieval at scale (issue 4): query latency of the exhaustive pass and of the LSH
// banding index, the index's recall against the exhaustive answer for resemblance >= 0.3, and
// the stores' size and add throughput, and index queries from 1, 4 and 16 concurrent clients.
// Prints markdown tables.
//  1. synthetic, in memory: N fingerprints at m = 1000 (default N = 10^6, 8 GB of keys). Each
//     component is, with probability 0.17, a value common to all fingerprints (a background
//     resemblance of ~0.03, like unrelated real shapes), else random; each query has 10 planted
//     relatives sharing 10 %, 20 %, ..., 100 % of its components.
//  2. an SQLite store and a PostgreSQL store (a private server; the CLI's path), each with
//     --store-shapes synthetic shapes in compact entries.
//  3. the real labelled shapes of the shared data (labels.tsv), fingerprinted and stored.
//
//   build/bench/retrieval [--synthetic 1000000] [--queries 200] [--exhaustive-queries 30]
//                         [--backends sqlite postgresql] [--bulk]
//                         [--store-exhaustive-queries 20] [--no-self-join]
//                         [--store-shapes 10000] [--no-real]
#include <libpq-fe.h>
#include <sqlite3.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "labelled_files.h"
#include "postgres_server.h"
#include "report_errors.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/retrieval/lsh_index.h"
#include "shapeprint/store/fingerprint_store.h"
#include "shapeprint/store/query_store.h"
#include "test_support.h"

using namespace shapeprint;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Latency {
  std::vector<double> ms;
  double median() const { return quantile(0.5); }
  double p99() const { return quantile(0.99); }
  double quantile(double q) const {
    if (ms.empty()) return 0;
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
  }
};

/// Keys of a fingerprint: each component copied from `base` (probability `shared`), common to
/// all (probability 0.17: background resemblance ~0.03, like unrelated real shapes), or random.
std::vector<std::uint64_t> synthetic_keys(std::mt19937_64& rng, int m,
                                          const std::vector<std::uint64_t>& common,
                                          const std::vector<std::uint64_t>* base, double shared) {
  return fixtures::synthetic_keys(rng, m, base, shared, &common, 0.17);
}

struct Comparison {
  Latency exhaustive, index;
  std::size_t relevant = 0, found = 0;  // pairs >= 0.3 by the exhaustive pass; of those by index
  double candidates = 0;                // mean candidates per indexed query
};

void print_comparison(const char* what, std::size_t n, const Comparison& c) {
  std::printf("| %s | %zu | %.3f / %.3f | %.3f / %.3f | %.0f | %zu / %zu = %.4f |\n", what, n,
              c.exhaustive.median(), c.exhaustive.p99(), c.index.median(), c.index.p99(),
              c.candidates, c.found, c.relevant,
              c.relevant ? static_cast<double>(c.found) / c.relevant : 1.0);
}

void synthetic_in_memory(std::size_t n, int queries, int exhaustive_queries) {
  const int m = 1000;
  std::mt19937_64 rng(11);
  std::vector<std::uint64_t> common(m);
  for (auto& c : common) c = rng();
  std::vector<std::vector<std::uint64_t>> query_keys;
  for (int q = 0; q < queries; ++q)
    query_keys.push_back(synthetic_keys(rng, m, common, nullptr, 0));
  auto start = Clock::now();
  PackedFingerprints packed(m);
  packed.reserve(n);
  const std::size_t planted = static_cast<std::size_t>(queries) * 10;
  for (std::size_t i = 0; i < n; ++i) {
    const bool relative = i < planted;
    const double shared = relative ? 0.1 * static_cast<double>(i % 10 + 1) : 0.0;
    packed.add(static_cast<std::int64_t>(i),
               synthetic_keys(rng, m, common, relative ? &query_keys[i / 10] : nullptr, shared));
  }
  const double generate = seconds_since(start);
  const LshBands bands = choose_lsh_bands(m, 0.3);
  start = Clock::now();
  const LshIndex index(packed, bands);
  const double build = seconds_since(start);
  std::fprintf(stderr, "generated %zu in %.1f s, index built in %.1f s\n", n, generate, build);

  Comparison c;
  for (int q = 0; q < queries; ++q) {
    auto t = Clock::now();
    const std::vector<std::size_t> candidates = index.candidates(query_keys[q]);
    const std::vector<Match> indexed = packed.rerank(query_keys[q], candidates, n, 0.3);
    c.index.ms.push_back(1e3 * seconds_since(t));
    c.candidates += static_cast<double>(candidates.size()) / queries;
    if (q < exhaustive_queries) {
      t = Clock::now();
      const std::vector<Match> all = packed.query(query_keys[q], n, 0.3);
      c.exhaustive.ms.push_back(1e3 * seconds_since(t));
      c.relevant += all.size();
      for (const Match& x : all)
        c.found += std::any_of(indexed.begin(), indexed.end(),
                               [&](const Match& y) { return y.id == x.id; });
    }
  }
  std::printf("\n## Synthetic fingerprints in memory (m = %d, LSH %d bands x %d rows)\n\n", m,
              bands.bands, bands.rows);
  std::printf("Generated in %.1f s; index built in %.1f s. Keys: %.2f GB; index: %.2f GB.\n\n",
              generate, build, n * m * 8.0 / 1e9, n * bands.bands * 12.0 / 1e9);
  std::printf(
      "| collection | fingerprints | exhaustive ms (median / p99) | index ms (median / p99) | "
      "mean candidates | recall at r >= 0.3 |\n|---|---|---|---|---|---|\n");
  print_comparison("synthetic", n, c);
  std::printf("\n(exhaustive: %d queries; index: %d queries; recall over the exhaustive ones)\n",
              exhaustive_queries, queries);
}

std::uintmax_t store_bytes(const std::string& path) {
  std::uintmax_t total = 0;
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"})
    if (fs::exists(path + suffix, ec)) total += fs::file_size(path + suffix);
  return total;
}

/// What `db init --normalize diagonal` with default parameters creates.
StoreHeader default_header() {
  StoreHeader h;
  h.params = resolve_parameters(ParameterRequest{}, 1.0);
  h.normalization = Normalization::Diagonal;
  h.lsh = choose_lsh_bands(h.params.m, h.lsh_threshold);
  return h;
}

/// A new, empty SQLite file in the temporary folder.
std::string fresh_store_path(const std::string& name) {
  const std::string path = (fs::temp_directory_path() / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  return path;
}

Comparison compare_paths(FingerprintStore& store, const std::vector<Fingerprint>& queries) {
  Comparison c;
  for (const Fingerprint& q : queries) {
    auto t = Clock::now();
    const std::vector<Match> all =
        query_store(store, q, 1u << 30, 0.3, QueryMethod::Exhaustive).matches;
    c.exhaustive.ms.push_back(1e3 * seconds_since(t));
    t = Clock::now();
    const StoreQueryResult index = query_store(store, q, 1u << 30, 0.3, QueryMethod::Index);
    const std::vector<Match>& indexed = index.matches;
    c.index.ms.push_back(1e3 * seconds_since(t));
    c.candidates += static_cast<double>(index.compared) / queries.size();
    c.relevant += all.size();
    for (const Match& x : all)
      c.found +=
          std::any_of(indexed.begin(), indexed.end(), [&](const Match& y) { return y.id == x.id; });
  }
  return c;
}

/// Bytes a store takes: the SQLite file with its log, or PostgreSQL's two tables with their
/// indexes and TOAST.
std::uintmax_t store_size(const std::string& location) {
  if (!is_server_location(location)) return store_bytes(location);
  PGconn* c = PQconnectdb(location.c_str());
  PGresult* r =
      PQexec(c,
             "SELECT pg_total_relation_size('shapes') + "
             "(SELECT sum(pg_total_relation_size(relid)) FROM pg_partition_tree('lsh_buckets'))");
  const std::uintmax_t bytes =
      PQresultStatus(r) == PGRES_TUPLES_OK ? std::stoull(PQgetvalue(r, 0, 0)) : 0;
  PQclear(r);
  PQfinish(c);
  return bytes;
}

void run_sql(const std::string& location, const char* sql) {
  PGconn* c = PQconnectdb(location.c_str());
  PGresult* r = PQexec(c, sql);
  const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK;
  const std::string error = PQerrorMessage(c);
  PQclear(r);
  PQfinish(c);
  if (!ok) throw std::runtime_error(std::string(sql) + ": " + error);
}

/// The same on an SQLite file, through a connection of its own.
void run_sqlite(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  std::string error;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK ||
      sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK)
    error = sqlite3_errmsg(db);
  sqlite3_close(db);
  if (!error.empty()) throw std::runtime_error(std::string(sql) + ": " + error);
}

long long sqlite_pragma(const std::string& path, const char* pragma) {
  sqlite3* db = nullptr;
  sqlite3_stmt* s = nullptr;
  long long value = -1;
  if (sqlite3_open(path.c_str(), &db) == SQLITE_OK &&
      sqlite3_prepare_v2(db, pragma, -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
    value = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return value;
}

/// `clients` threads, each with its own connection (as separate processes would have), each
/// querying the index `per_client` times in turn over `queries`: every latency, and the errors.
struct LoadResult {
  Latency latency;
  double queries_per_second = 0;
  int errors = 0;
};
LoadResult concurrent_queries(const std::string& location, const std::vector<Fingerprint>& queries,
                              int clients, int per_client) {
  LoadResult out;
  std::vector<std::vector<double>> ms(clients);
  std::atomic<int> errors{0};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      try {
        const auto store = open_store(location);
        for (int k = 0; k < per_client; ++k) {
          const auto t = Clock::now();
          query_store(*store, queries[(c * per_client + k) % queries.size()], 10, 0.3,
                      QueryMethod::Index);
          ms[c].push_back(1e3 * seconds_since(t));
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "client %d: %s\n", c, e.what());
        ++errors;
      }
    });
  for (std::thread& t : threads) t.join();
  out.queries_per_second = clients * per_client / seconds_since(start);
  for (const auto& v : ms) out.latency.ms.insert(out.latency.ms.end(), v.begin(), v.end());
  out.errors = errors;
  return out;
}

/// `bulk`: the index is built after the load (docs/database.md, "A first load of millions")
/// instead of kept up to date row by row: on PostgreSQL its primary key is dropped before and
/// added after; on SQLite, whose key is the table's (WITHOUT ROWID), the rows go into a plain
/// table and are copied into the keyed one in key order at the end.
/// `compared`: how many of the 20 queries also run exhaustively (recall is over those);
/// `self_join`: whether the LSH self-join in SQL is timed too.
void synthetic_store(std::size_t n, bool postgres, bool bulk, int compared, bool self_join) {
  const std::string location = postgres ? fixtures::PostgresServer::instance().create_database()
                                        : fresh_store_path("shapeprint_bench_store.db");
  const char* backend = postgres ? "PostgreSQL" : "SQLite";
  const StoreHeader h = default_header();
  auto store = create_store(location, h);
  if (bulk && postgres)
    run_sql(location, "ALTER TABLE lsh_buckets DROP CONSTRAINT lsh_buckets_pkey");
  if (bulk && !postgres)
    run_sqlite(location,
               "ALTER TABLE lsh_buckets RENAME TO lsh_buckets_keyed; CREATE TABLE "
               "lsh_buckets(band INTEGER NOT NULL, bucket INTEGER NOT NULL, shape INTEGER NOT "
               "NULL)");
  std::mt19937_64 rng(5);
  const int m = h.params.m;
  std::vector<std::uint64_t> common(m);
  for (auto& c : common) c = rng();
  std::vector<Fingerprint> queries;
  for (int q = 0; q < 20; ++q)
    queries.push_back(fixtures::synthetic_fingerprint(h.params, "q" + std::to_string(q),
                                                      synthetic_keys(rng, m, common, nullptr, 0)));
  const std::size_t batch = 1000;
  double add_seconds = 0;
  for (std::size_t start = 0; start < n; start += batch) {
    std::vector<StoredShape> shapes;
    for (std::size_t i = start; i < std::min(n, start + batch); ++i) {
      const bool relative = i < 200;
      const std::vector<std::uint64_t> base = relative ? min_hash_keys(queries[i / 10]) : common;
      StoredShape s;
      char name[32];
      std::snprintf(name, sizeof name, "s%zu", i);
      s.record.name = name;
      s.record.source = "/synthetic/" + s.record.name;
      s.fingerprint = fixtures::synthetic_fingerprint(
          h.params, s.record.name,
          synthetic_keys(rng, m, common, relative ? &base : nullptr, 0.1 * (i % 10 + 1)));
      shapes.push_back(std::move(s));
    }
    const auto t = Clock::now();
    store->add(shapes);
    add_seconds += seconds_since(t);
    if ((start / batch) % 100 == 99)
      std::fprintf(stderr, "%s: %zu stored, %.0f shapes/s\n", backend, start + batch,
                   (start + batch) / add_seconds);
  }
  std::printf("\n## %s store, synthetic shapes (m = %d, LSH %d x %d, %s entries%s)\n\n", backend, m,
              h.lsh.bands, h.lsh.rows, to_string(h.entries).c_str(),
              bulk ? ", index built after the load" : "");
  if (bulk) {
    const auto t = Clock::now();
    if (postgres)
      run_sql(location,
              "SET maintenance_work_mem = '1GB'; ALTER TABLE lsh_buckets ADD PRIMARY KEY (band, "
              "bucket, shape)");
    else
      run_sqlite(location,
                 "PRAGMA cache_size = -1048576; BEGIN; INSERT INTO lsh_buckets_keyed SELECT band, "
                 "bucket, shape FROM lsh_buckets ORDER BY band, bucket, shape; DROP TABLE "
                 "lsh_buckets; ALTER TABLE lsh_buckets_keyed RENAME TO lsh_buckets; COMMIT; "
                 "PRAGMA wal_checkpoint(TRUNCATE)");
    const double index_seconds = seconds_since(t);
    std::printf(
        "Load without the index: %.0f shapes/s; building the index afterwards took %.1f s, so "
        "%.0f shapes/s in all.\n\n",
        n / add_seconds, index_seconds, n / (add_seconds + index_seconds));
  }
  const std::uintmax_t bytes = store_size(location);
  std::printf(
      "%zu shapes added in batches of %zu (one client): %.0f shapes/s (storing only). Size: "
      "%.1f MB, %.1f kB per shape.\n\n",
      n, batch, n / add_seconds, bytes / 1e6, bytes / 1e3 / n);
  if (!postgres) {
    const long long free_pages = sqlite_pragma(location, "PRAGMA freelist_count"),
                    page = sqlite_pragma(location, "PRAGMA page_size");
    std::printf("Of that, %.1f MB are free pages (%.1f kB per shape in use).\n\n",
                free_pages * page / 1e6, (bytes - free_pages * page) / 1e3 / n);
  }
  if (postgres) {
    // Straight after a bulk load the planner has no statistics on the new rows.
    const LoadResult before = concurrent_queries(location, queries, 1, 20);
    const auto t = Clock::now();
    run_sql(location, "ANALYZE");
    std::printf(
        "Index queries before ANALYZE: median %.2f ms, p99 %.2f ms; ANALYZE took %.1f s.\n\n",
        before.latency.median(), before.latency.p99(), seconds_since(t));
  }
  const Comparison c =
      compare_paths(*store, std::vector<Fingerprint>(queries.begin(), queries.begin() + compared));
  std::printf(
      "| collection | fingerprints | exhaustive ms (median / p99) | index ms (median / p99) | "
      "mean candidates | recall at r >= 0.3 |\n|---|---|---|---|---|---|\n");
  print_comparison(backend, n, c);
  std::printf("\n(%d queries; exhaustive = read every stored key, then scan)\n\n", compared);
  std::printf(
      "| concurrent clients | index ms (median / p99) | queries/s | errors |\n|---|---|---|---|\n");
  for (int clients : {1, 4, 16}) {
    const LoadResult r = concurrent_queries(location, queries, clients, 20);
    std::printf("| %d | %.2f / %.2f | %.0f | %d |\n", clients, r.latency.median(), r.latency.p99(),
                r.queries_per_second, r.errors);
  }
  if (!self_join) return;
  const auto join_start = Clock::now();
  const std::size_t pairs = store->lsh_pairs().size();
  std::printf(
      "\nThe LSH self-join in SQL (FingerprintStore::lsh_pairs, what `duplicates --db` runs on a "
      "store banded no higher than --min): %zu candidate pairs among %zu shapes in %.2f s.\n",
      pairs, n, seconds_since(join_start));
}

void real_shapes() {
  const auto labels_file = fixtures::data_file("labels.tsv");
  if (!labels_file) {
    std::fprintf(stderr, "shared data missing: skipping the real shapes\n");
    return;
  }
  const std::map<std::string, std::string> labels = read_labels(*labels_file);
  std::vector<std::string> files;
  for (const bench::LabelledFile& f : bench::labelled_files(*labels_file)) files.push_back(f.path);
  const std::string path = fresh_store_path("shapeprint_bench_real.db");
  const StoreHeader h = default_header();
  auto store = create_store(path, h);
  std::vector<StoredShape> shapes(files.size());
  auto t = Clock::now();
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
    shapes[i].fingerprint =
        fingerprint_surface(normalized(read_surface(files[i]), h.normalization), h.params);
    shapes[i].fingerprint.name = shape_name(files[i]);
    shapes[i].record.name = shapes[i].fingerprint.name;
    shapes[i].record.source = files[i];
    shapes[i].record.label = labels.at(shapes[i].record.name);
  });
  const double fingerprinting = seconds_since(t);
  t = Clock::now();
  store->add(shapes);
  const double storing = seconds_since(t);
  std::vector<Fingerprint> queries;
  for (const StoredShape& s : shapes) queries.push_back(s.fingerprint);
  const Comparison c = compare_paths(*store, queries);
  std::printf(
      "\n## Real shapes (the %zu labelled shapes of the shared data, normalised to unit "
      "diagonal, default parameters)\n\n",
      shapes.size());
  std::printf(
      "Fingerprinting %.1f s (%.2f shapes/s on all cores), storing %.3f s. On disk: %.2f MB.\n\n",
      fingerprinting, shapes.size() / fingerprinting, storing, store_bytes(path) / 1e6);
  std::printf(
      "| collection | fingerprints | exhaustive ms (median / p99) | index ms (median / p99) | "
      "mean candidates | recall at r >= 0.3 |\n|---|---|---|---|---|---|\n");
  print_comparison("SQLite, real", shapes.size(), c);
  std::printf(
      "\n(every stored shape queried once; pairs with r >= 0.3 include each shape with itself)\n");
}

}  // namespace

int bench_main(int argc, char** argv) {
  CLI::App app("retrieval benchmark: exhaustive vs LSH index, store size and throughput");
  std::size_t synthetic = 1000000, store_shapes = 10000;
  int queries = 200, exhaustive_queries = 30;
  bool no_real = false;
  app.add_option("--synthetic", synthetic, "in-memory synthetic fingerprints (0 = skip)");
  app.add_option("--queries", queries, "queries against the synthetic collection");
  app.add_option("--exhaustive-queries", exhaustive_queries, "of those, also run exhaustively");
  app.add_option("--store-shapes", store_shapes, "synthetic shapes in each store (0 = skip)");
  std::vector<std::string> backends = {"sqlite", "postgresql"};
  bool bulk = false, no_self_join = false;
  int store_compared = 20;
  app.add_option("--store-exhaustive-queries", store_compared,
                 "of the 20 store queries, those also run exhaustively")
      ->check(CLI::Range(1, 20));
  app.add_flag("--no-self-join", no_self_join, "do not time the stores' LSH self-join");
  app.add_flag("--bulk", bulk, "build the stores' bucket index after the load, not row by row");
  app.add_option("--backends", backends, "stores to fill: sqlite, postgresql")
      ->check(CLI::IsMember({"sqlite", "postgresql"}));
  app.add_flag("--no-real", no_real, "skip the real shared shapes");
  CLI11_PARSE(app, argc, argv);
  if (synthetic > 0) synthetic_in_memory(synthetic, queries, std::min(queries, exhaustive_queries));
  if (store_shapes > 0)
    for (const std::string& backend : backends)
      synthetic_store(store_shapes, backend == "postgresql", bulk, store_compared, !no_self_join);
  if (!no_real) real_shapes();
  return 0;
}

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
