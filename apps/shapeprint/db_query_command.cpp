// shapeprint db query DB QUERY: the stored shapes that most resemble QUERY, best first, found by
// the LSH index (candidates re-ranked exactly) or by an exhaustive pass over every fingerprint.
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct QueryCommand {
  std::string location, query;
  SearchOptions search;
  std::string method = "auto";
  std::vector<double> viewpoint;
  bool json = false;
};

void run(const QueryCommand& c) {
  const std::unique_ptr<FingerprintStore> store = open_store(c.location);
  const Fingerprint query = fingerprint_for_store(c.query, *store, read_options_for(c.viewpoint));
  SearchOptions options = c.search;
  options.method = query_method_from_string(c.method);
  const StoreSearch result = search_store(*store, query, options);
  if (c.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const SearchHit& hit : result.hits) out.push_back(to_json(hit));
    print_json(out);
    return;
  }
  std::fprintf(stderr, "%s: %zu %s compared, m = %d\n", query.name.c_str(), result.compared,
               result.used_index ? "LSH candidates" : "stored fingerprints",
               store->header().params.m);
  for (std::size_t i = 0; i < result.hits.size(); ++i) {
    const SearchHit& hit = result.hits[i];
    std::printf("%zu\t%.4f\t%s\t%s\n", i + 1, hit.resemblance, hit.record.name.c_str(),
                hit.record.label.empty() ? "-" : hit.record.label.c_str());
  }
}

}  // namespace

void register_db_query_command(CLI::App& db) {
  auto c = std::make_shared<QueryCommand>();
  CLI::App* sub = db.add_subcommand("query", "the stored shapes most resembling a query shape");
  add_db_argument(*sub, c->location);
  sub->add_option("query", c->query, "mesh, scan or .fp file")->required();
  sub->add_option("--top", c->search.top, "at most this many results")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--min", c->search.min_resemblance, "only results at least this resembling")
      ->capture_default_str()
      ->check(within(0.0, 1.0));
  sub->add_option("--method", c->method,
                  "index (LSH candidates, re-ranked), exhaustive, or auto (index when --min is at "
                  "least the database's LSH threshold)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "index", "exhaustive"}));
  add_viewpoint_option(*sub, c->viewpoint);
  sub->add_flag("--json", c->json,
                "print a JSON list of {name, resemblance, matches, label, source}");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
