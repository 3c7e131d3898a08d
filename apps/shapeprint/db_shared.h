// Steps shared by the `db` subcommands, `embed` and `evaluate`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "shapeprint/applications/shape_store.h"
#include "shapeprint/io/read_surface.h"

namespace shapeprint::cli {

/// load_collection of the store at `location`, with the labels of the TSV `labels_path` (if any).
Collection load_collection(const std::string& location, const std::string& labels_path);

/// Adds the positional DB argument (an SQLite file, or a PostgreSQL URI or DSN).
void add_db_argument(CLI::App& command, std::string& location);

void register_db_init_command(CLI::App& db);
void register_db_add_command(CLI::App& db);
void register_db_query_command(CLI::App& db);
void register_db_manage_commands(CLI::App& db);  // list, info, remove
void register_db_upgrade_command(CLI::App& db);

}  // namespace shapeprint::cli
