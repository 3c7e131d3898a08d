#include "db_shared.h"

#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shared_options.h"

namespace shapeprint::cli {

Collection load_collection(const std::string& location, const std::string& labels_path) {
  const std::unique_ptr<FingerprintStore> store = open_store(location);
  Collection c;
  c.m = store->header().params.m;
  PackedFingerprints packed(c.m);
  for (StoredShape& s : store->load({})) {
    packed.add(s.record.id, min_hash_keys(s.fingerprint));
    c.shapes.push_back(std::move(s.record));
  }
  if (!labels_path.empty()) {
    const std::map<std::string, std::string> labels = read_labels(labels_path);
    for (ShapeRecord& r : c.shapes)
      if (auto it = labels.find(r.name); it != labels.end()) r.label = it->second;
  }
  c.resemblance = resemblance_matrix(packed);
  return c;
}

void add_db_argument(CLI::App& command, std::string& location) {
  command
      .add_option("db", location,
                  "database: an SQLite file, or a PostgreSQL URI (postgresql://...) or DSN")
      ->required();
}

}  // namespace shapeprint::cli
