#include "db_shared.h"

#include "shapeprint/io/read_labels.h"

namespace shapeprint::cli {

Collection load_collection(const std::string& location, const std::string& labels_path) {
  const std::unique_ptr<FingerprintStore> store = open_store(location);
  return load_collection(*store, labels_path.empty() ? std::map<std::string, std::string>{}
                                                     : read_labels(labels_path));
}

void add_db_argument(CLI::App& command, std::string& location) {
  command
      .add_option("db", location,
                  "database: an SQLite file, or a PostgreSQL URI (postgresql://...) or DSN")
      ->required();
}

}  // namespace shapeprint::cli
