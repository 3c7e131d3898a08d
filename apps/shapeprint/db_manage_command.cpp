// shapeprint db list|info|remove DB: what a database holds, and taking shapes out of it.
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct ManageCommand {
  std::string location;
  std::vector<std::string> names;
  bool json = false;
};

void list(const ManageCommand& c) {
  const std::vector<ShapeRecord> shapes = open_store(c.location)->list();
  if (c.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const ShapeRecord& s : shapes) out.push_back(to_json(s));
    print_json(out);
    return;
  }
  for (const ShapeRecord& s : shapes)
    std::printf("%s\t%s\t%llu shingles\t%s\n", s.name.c_str(),
                s.label.empty() ? "-" : s.label.c_str(),
                static_cast<unsigned long long>(s.shingles), s.source.c_str());
}

void info(const ManageCommand& c) {
  const std::unique_ptr<FingerprintStore> store = open_store(c.location);
  const StoreHeader& h = store->header();
  const std::size_t count = store->list().size();
  if (c.json) {
    print_json(
        {{"location", store->location()},
         {"schema_version", h.schema_version},
         {"shapes", count},
         {"normalization", to_string(h.normalization)},
         {"entries", to_string(h.entries)},
         {"lsh", {{"bands", h.lsh.bands}, {"rows", h.lsh.rows}, {"threshold", h.lsh_threshold}}},
         {"parameters", to_json(h.params)}});
    return;
  }
  std::printf("database        %s (schema version %d)\n", store->location().c_str(),
              h.schema_version);
  std::printf("shapes          %zu\n", count);
  std::printf("normalisation   %s\n", to_string(h.normalization).c_str());
  std::printf("entries         %s\n", to_string(h.entries).c_str());
  std::printf("delta, rho      %.6g, %.6g\n", h.params.sampling.delta, h.params.shingles.rho);
  std::printf("m               %d\n", h.params.m);
  std::printf("LSH index       %d bands x %d rows, tuned for resemblance %.2f\n", h.lsh.bands,
              h.lsh.rows, h.lsh_threshold);
}

void remove(const ManageCommand& c) {
  open_store(c.location)->remove(c.names);
  std::fprintf(stderr, "removed %zu shapes\n", c.names.size());
}

}  // namespace

void register_db_manage_commands(CLI::App& db) {
  auto c = std::make_shared<ManageCommand>();
  CLI::App* l = db.add_subcommand("list", "the stored shapes: name, label, shingles, source");
  add_db_argument(*l, c->location);
  l->add_flag("--json", c->json, "print a JSON list");
  l->callback([c] { list(*c); });

  CLI::App* i = db.add_subcommand("info", "the database's parameters and size");
  add_db_argument(*i, c->location);
  i->add_flag("--json", c->json, "print JSON");
  i->callback([c] { info(*c); });

  CLI::App* r = db.add_subcommand("remove", "remove shapes by name (all or none)");
  add_db_argument(*r, c->location);
  r->add_option("names", c->names, "shape names (see db list)")->required()->expected(1, -1);
  r->callback([c] { remove(*c); });
}

}  // namespace shapeprint::cli
