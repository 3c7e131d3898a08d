// shapeprint db query DB QUERY: the stored shapes that most resemble QUERY, best first, found by
// the LSH index (candidates re-ranked exactly) or by an exhaustive pass over every fingerprint.
#include <cstdio>
#include <map>
#include <memory>

#include "db_shared.h"
#include "shapeprint/store/query_store.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct QueryCommand {
  std::string location, query;
  std::size_t top = 10;
  double min_resemblance = 0.0;
  std::string method = "auto";
  std::vector<double> viewpoint;
  bool json = false;
};

void run(const QueryCommand& c) {
  const std::unique_ptr<FingerprintStore> store = open_store(c.location);
  ReadOptions read;
  if (c.viewpoint.size() == 3)
    read.viewpoint = Eigen::Vector3d(c.viewpoint[0], c.viewpoint[1], c.viewpoint[2]);
  const Fingerprint query = fingerprint_for_store(c.query, *store, read);
  const std::vector<std::uint64_t> keys = min_hash_keys(query);

  const QueryMethod method = c.method == "index"        ? QueryMethod::Index
                             : c.method == "exhaustive" ? QueryMethod::Exhaustive
                                                        : QueryMethod::Auto;
  const StoreQueryResult result = query_store(*store, keys, c.top, c.min_resemblance, method);
  const std::vector<Match>& matches = result.matches;
  std::vector<std::int64_t> ids;
  for (const Match& m : matches) ids.push_back(m.id);
  std::map<std::int64_t, ShapeRecord> records;
  for (StoredShape& s : store->load(ids)) records[s.record.id] = std::move(s.record);

  if (c.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Match& m : matches) {
      const ShapeRecord& r = records.at(m.id);
      out.push_back({{"name", r.name},
                     {"resemblance", m.resemblance},
                     {"matches", m.matches},
                     {"label", r.label},
                     {"source", r.source}});
    }
    print_json(out);
    return;
  }
  std::fprintf(stderr, "%s: %zu %s compared, m = %d\n", query.name.c_str(), result.compared,
               result.used_index ? "LSH candidates" : "stored fingerprints",
               store->header().params.m);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const ShapeRecord& r = records.at(matches[i].id);
    std::printf("%zu\t%.4f\t%s\t%s\n", i + 1, matches[i].resemblance, r.name.c_str(),
                r.label.empty() ? "-" : r.label.c_str());
  }
}

}  // namespace

void register_db_query_command(CLI::App& db) {
  auto c = std::make_shared<QueryCommand>();
  CLI::App* sub = db.add_subcommand("query", "the stored shapes most resembling a query shape");
  add_db_argument(*sub, c->location);
  sub->add_option("query", c->query, "mesh, scan or .fp file")->required();
  sub->add_option("--top", c->top, "at most this many results")->capture_default_str();
  sub->add_option("--min", c->min_resemblance, "only results at least this resembling")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--method", c->method,
                  "index (LSH candidates, re-ranked), exhaustive, or auto (index when --min is at "
                  "least the database's LSH threshold)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "index", "exhaustive"}));
  sub->add_option("--viewpoint", c->viewpoint, "scanner position x y z for a point-cloud query")
      ->expected(3);
  sub->add_flag("--json", c->json,
                "print a JSON list of {name, resemblance, matches, label, source}");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
