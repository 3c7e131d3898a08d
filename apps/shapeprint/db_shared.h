// Steps shared by the `db` subcommands, `embed` and `evaluate`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "shapeprint/io/read_surface.h"
#include "shapeprint/applications/shape_store.h"

namespace shapeprint::cli {

/// Every stored shape and the estimated resemblance of every pair; labels from `labels_path` (a
/// labels TSV, when not empty) replace the stored ones for the shapes it names.
struct Collection {
  std::vector<ShapeRecord> shapes;
  std::vector<std::vector<double>> resemblance;
  int m = 0;
};
Collection load_collection(const std::string& location, const std::string& labels_path);

/// Adds the positional DB argument (an SQLite file, or a PostgreSQL URI or DSN).
void add_db_argument(CLI::App& command, std::string& location);

void register_db_init_command(CLI::App& db);
void register_db_add_command(CLI::App& db);
void register_db_query_command(CLI::App& db);
void register_db_manage_commands(CLI::App& db);  // list, info, remove

}  // namespace shapeprint::cli
