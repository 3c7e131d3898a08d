// Bytes per stored shape (issue 31, part 2). The labelled shapes of the shared data, fingerprinted
// as a `db init --normalize diagonal` store does, are stored with compact entries and keys only,
// in SQLite and PostgreSQL, beside the rows of schema version 1 (the whole .fp file and 64-bit
// keys, 64-bit buckets and an index by shape), rebuilt here in an SQLite file of that layout.
// Beside the sizes, what the compact form changes, on the same fingerprints: every pair's estimate,
// the leave-one-out retrieval scores of `evaluate`, and the verified share and motion of every pair
// that resembles (estimate >= 0.2). Then N synthetic fingerprints in each form (the size of a
// large store, whose B-trees fill differently) and the rate of adding computed fingerprints.
//
//   build/bench/store_size [--synthetic 20000]
#include <libpq-fe.h>
#include <sqlite3.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "labelled_files.h"
#include "postgres_server.h"
#include "report_errors.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/shape_store.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/retrieval/retrieval_scores.h"
#include "shapeprint/store/fingerprint_for_store.h"
#include "test_support.h"
#include "version_1_store.h"

using namespace shapeprint;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// Bytes per shape: the shapes table with its name index, the LSH index, and the whole file
/// (SQLite) or both tables with their indexes and TOAST (PostgreSQL).
struct Size {
  double shapes = 0, index = 0, total = 0;
};

/// Runs `sql` on an SQLite file and returns its first column of every row as doubles.
std::vector<std::pair<std::string, double>> sqlite_rows(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
    throw std::runtime_error(path + ": " + sqlite3_errmsg(db));
  std::vector<std::pair<std::string, double>> out;
  while (sqlite3_step(s) == SQLITE_ROW)
    out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)),
                     sqlite3_column_double(s, 1));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

Size sqlite_size(const std::string& path, std::size_t n) {
  Size out;
  for (const auto& [table, bytes] :
       sqlite_rows(path, "SELECT name, SUM(pgsize) FROM dbstat GROUP BY name")) {
    if (table.rfind("lsh_buckets", 0) == 0) out.index += bytes / n;
    if (table == "shapes" || table == "sqlite_autoindex_shapes_1") out.shapes += bytes / n;
  }
  out.total = static_cast<double>(fs::file_size(path)) / n;
  return out;
}

Size postgres_size(const std::string& uri, std::size_t n) {
  PGconn* c = PQconnectdb(uri.c_str());
  PQclear(PQexec(c, "VACUUM ANALYZE"));
  PGresult* r =
      PQexec(c,
             "SELECT pg_total_relation_size('shapes'), "
             "(SELECT sum(pg_total_relation_size(relid)) FROM pg_partition_tree('lsh_buckets'))");
  Size out;
  if (PQresultStatus(r) == PGRES_TUPLES_OK) {
    out.shapes = std::stod(PQgetvalue(r, 0, 0)) / n;
    out.index = std::stod(PQgetvalue(r, 0, 1)) / n;
    out.total = out.shapes + out.index;
  }
  PQclear(r);
  PQfinish(c);
  return out;
}

std::string fresh_file(const std::string& name) {
  const std::string path = (fs::temp_directory_path() / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  return path;
}

void print_size(const char* what, const Size& s) {
  std::printf("| %s | %.0f | %.0f | %.0f |\n", what, s.shapes, s.index, s.total);
}

double rotation_between(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return fixtures::rotation_degrees(a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>());
}

int bench_main(int argc, char** argv) {
  CLI::App app("bytes per stored shape: compact entries and keys only against whole entries");
  std::size_t synthetic = 20000;
  app.add_option("--synthetic", synthetic, "synthetic fingerprints stored in each form")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const auto labels_file = fixtures::data_file("labels.tsv");
  if (!labels_file) return std::fprintf(stderr, "shared data missing (SHAPEPRINT_DATA)\n"), 1;
  std::vector<std::string> paths, labels;
  for (const bench::LabelledFile& f : bench::labelled_files(*labels_file))
    paths.push_back(f.path), labels.push_back(f.label);
  const std::size_t n = paths.size();

  StoreRequest request;
  request.normalization = Normalization::Diagonal;
  std::map<std::string, std::unique_ptr<FingerprintStore>> sqlite, postgres;
  for (EntryForm entries : {EntryForm::Compact, EntryForm::KeysOnly}) {
    request.entries = entries;
    const std::string name = to_string(entries);
    sqlite[name] =
        create_store(fresh_file("shapeprint_size_" + name + ".db"), make_store_header(request));
    postgres[name] = create_store(fixtures::PostgresServer::instance().create_database(),
                                  make_store_header(request));
  }
  const FingerprintStore& compact_store = *sqlite.at("compact");
  std::vector<Fingerprint> whole(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    whole[i] = fingerprint_for_store(paths[i], compact_store);
  });
  for (auto* stores : {&sqlite, &postgres})
    for (auto& [name, store] : *stores) add_to_store(*store, whole, paths, {});
  const std::string version_1 = fresh_file("shapeprint_size_version_1.db");
  {
    std::vector<StoredShape> rows;
    for (std::size_t i = 0; i < n; ++i)
      rows.push_back({{0, whole[i].name, paths[i], labels[i]}, whole[i]});
    fixtures::write_version_1_store(version_1, compact_store.header(), rows);
  }

  std::printf("## Bytes per stored shape, %zu labelled shared shapes (m = %d)\n\n", n,
              compact_store.header().params.m);
  std::printf("| store | shapes table | LSH index | whole |\n|---|---|---|---|\n");
  print_size("SQLite, schema 1 (whole .fp, 64-bit keys and buckets)", sqlite_size(version_1, n));
  for (const auto& [name, store] : sqlite)
    print_size(("SQLite, " + name).c_str(), sqlite_size(store->location(), n));
  for (const auto& [name, store] : postgres)
    print_size(("PostgreSQL, " + name).c_str(), postgres_size(store->location(), n));

  // What the compact form changes, on the same fingerprints.
  const std::vector<StoredShape> stored = sqlite.at("compact")->load({});
  std::vector<std::vector<double>> full_matrix(n, std::vector<double>(n, 1.0));
  double worst_estimate = 0, worst_verified = 0, worst_rotation = 0;
  std::string worst_rotation_pair;
  int more_matches = 0, verified_pairs = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const ResemblanceEstimate full = estimate_resemblance(whole[i], whole[j]);
      const ResemblanceEstimate compact =
          estimate_resemblance(stored[i].fingerprint, stored[j].fingerprint);
      full_matrix[i][j] = full_matrix[j][i] = full.resemblance;
      worst_estimate = std::max(worst_estimate, std::abs(compact.resemblance - full.resemblance));
      more_matches += compact.matches - full.matches;
      if (full.resemblance < 0.2) continue;
      ++verified_pairs;
      const VerifiedOverlap v = verify_overlap(whole[i], whole[j]);
      const VerifiedOverlap w = verify_overlap(stored[i].fingerprint, stored[j].fingerprint);
      worst_verified = std::max(worst_verified, std::abs(v.verified - w.verified));
      const double turn = rotation_between(v.a_to_b, w.a_to_b);
      if (v.inliers >= 5 && turn > worst_rotation) {
        worst_rotation = turn;
        worst_rotation_pair = whole[i].name + " / " + whole[j].name + ", " +
                              std::to_string(v.inliers) + " and " + std::to_string(w.inliers) +
                              " inliers of " + std::to_string(v.matches) + " matches";
      }
    }
  const RetrievalScores full_scores = evaluate_retrieval(full_matrix, labels).overall;
  const RetrievalScores compact_scores =
      evaluate_retrieval(load_collection(*sqlite.at("compact")).resemblance, labels).overall;
  std::printf("\n## What the compact form changes (the same %zu fingerprints)\n\n", n);
  std::printf("| figure | whole entries | compact entries |\n|---|---|---|\n");
  std::printf("| retrieval NN / first tier / DCG | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f |\n",
              full_scores.nn, full_scores.first_tier, full_scores.dcg, compact_scores.nn,
              compact_scores.first_tier, compact_scores.dcg);
  std::printf("| largest change of a pair's estimate (%zu pairs) | - | %.4f |\n", n * (n - 1) / 2,
              worst_estimate);
  std::printf("| components agreeing by 16-bit chance, all pairs | - | %d |\n", more_matches);
  std::printf("| largest change of the verified share (%d pairs >= 0.2) | - | %.4f |\n",
              verified_pairs, worst_verified);
  std::printf(
      "| largest change of the verified motion (pairs of >= 5 inliers) | - | %.3f deg (%s) |\n",
      worst_rotation, worst_rotation_pair.c_str());

  // At scale: synthetic fingerprints with random keys and locations.
  std::printf("\n## %zu synthetic fingerprints per store\n\n", synthetic);
  std::printf("| store | shapes table | LSH index | whole | adds/s (computed fingerprints) |\n");
  std::printf("|---|---|---|---|---|\n");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> coordinate(0, 1);
  const FingerprintParams& params = compact_store.header().params;
  std::vector<StoredShape> batch;
  for (auto* stores : {&sqlite, &postgres})
    for (auto& [name, store] : *stores) {
      const bool is_sqlite = stores == &sqlite;
      std::unique_ptr<FingerprintStore> big =
          create_store(is_sqlite ? fresh_file("shapeprint_size_big_" + name + ".db")
                                 : fixtures::PostgresServer::instance().create_database(),
                       store->header());
      double seconds = 0;
      for (std::size_t done = 0; done < synthetic;) {
        batch.clear();
        for (; batch.size() < 1000 && done < synthetic; ++done) {
          StoredShape s;
          s.fingerprint =
              fixtures::synthetic_fingerprint(params, "s" + std::to_string(done),
                                              fixtures::synthetic_keys(rng, params.m, nullptr, 0));
          for (MinHashEntry& e : s.fingerprint.entries)
            e.centre = {coordinate(rng), coordinate(rng), coordinate(rng)};
          s.record.name = s.fingerprint.name;
          batch.push_back(std::move(s));
        }
        const auto t = Clock::now();
        big->add(batch);
        seconds += std::chrono::duration<double>(Clock::now() - t).count();
      }
      const Size s = is_sqlite ? sqlite_size(big->location(), synthetic)
                               : postgres_size(big->location(), synthetic);
      std::printf("| %s, %s | %.0f | %.0f | %.0f | %.0f |\n", is_sqlite ? "SQLite" : "PostgreSQL",
                  name.c_str(), s.shapes, s.index, s.total, synthetic / seconds);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
