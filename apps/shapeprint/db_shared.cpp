#include "db_shared.h"

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shared_options.h"

namespace shapeprint::cli {

Fingerprint fingerprint_for_store(const std::string& path, const FingerprintStore& store,
                                  const ReadOptions& read) {
  if (is_fingerprint_file(path)) {
    Fingerprint fp = read_fingerprint(path);
    store.require_compatible(fp);
    return fp;
  }
  const Surface surface = normalized(read_surface(path, read), store.header().normalization);
  Fingerprint fp = fingerprint_surface(surface, store.header().params);
  fp.name = shape_name(path);
  return fp;
}

void add_db_argument(CLI::App& command, std::string& location) {
  command
      .add_option("db", location,
                  "database: an SQLite file, or a PostgreSQL URI (postgresql://...) or DSN")
      ->required();
}

}  // namespace shapeprint::cli
