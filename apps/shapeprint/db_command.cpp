// shapeprint db init|add|list|info|remove|query|upgrade: a shape database (docs/database.md).
#include "commands.h"
#include "db_shared.h"

namespace shapeprint::cli {

void register_db_command(CLI::App& app) {
  CLI::App* db = app.add_subcommand("db", "a shape database: store fingerprints, query them");
  db->require_subcommand(1);
  register_db_init_command(*db);
  register_db_add_command(*db);
  register_db_query_command(*db);
  register_db_manage_commands(*db);
  register_db_upgrade_command(*db);
}

}  // namespace shapeprint::cli
