// shapeprint db upgrade OLD NEW [--entries compact|keys-only]: a store of schema version 1 copied
// into a new store of this build's version, with every shape; the old store is left as it was.
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shapeprint/store/upgrade_store.h"
#include "shapeprint/util/progress.h"

namespace shapeprint::cli {
namespace {

struct UpgradeCommand {
  std::string old_location, new_location;
  std::string entries = "compact";
  bool quiet = false;
};

void run(const UpgradeCommand& c) {
  std::unique_ptr<ProgressBar> bar;
  std::size_t shown = 0;
  const std::size_t copied =
      upgrade_store(c.old_location, c.new_location, entry_form_from_string(c.entries),
                    [&](std::size_t done, std::size_t total) {
                      if (!bar) bar = std::make_unique<ProgressBar>("copying", total, !c.quiet);
                      bar->advance(done - shown);
                      shown = done;
                    });
  if (bar) bar->finish();
  if (!c.quiet)
    std::fprintf(stderr, "copied %zu shapes from %s into %s (%s entries)\n", copied,
                 c.old_location.c_str(), c.new_location.c_str(), c.entries.c_str());
}

}  // namespace

void register_db_upgrade_command(CLI::App& db) {
  auto c = std::make_shared<UpgradeCommand>();
  CLI::App* sub = db.add_subcommand(
      "upgrade", "copy a store of schema version 1 into a new store of this version");
  sub->add_option("old", c->old_location, "the store to copy (an SQLite file or a PostgreSQL URI)")
      ->required();
  sub->add_option("new", c->new_location, "where the new store is created (must not exist)")
      ->required();
  sub->add_option("--entries", c->entries,
                  "what the new store keeps of each shape: compact or keys-only")
      ->capture_default_str()
      ->check(CLI::IsMember({"compact", "keys-only"}));
  sub->add_flag("-q,--quiet", c->quiet, "no progress on stderr");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
