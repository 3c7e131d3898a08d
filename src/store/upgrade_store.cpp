#include "shapeprint/store/upgrade_store.h"

#include <filesystem>

#include "backends.h"

namespace shapeprint {

std::size_t upgrade_store(const std::string& old_location, const std::string& new_location,
                          EntryForm entries,
                          const std::function<void(std::size_t, std::size_t)>& progress) {
  if (old_location == new_location)
    throw StoreError(new_location, "is the store being upgraded: give a new location");
  std::unique_ptr<FingerprintStore> target;
  std::size_t copied = 0, total = 0;
  const auto on_header = [&](const StoreHeader& old_header, std::size_t shapes) {
    StoreHeader header = old_header;
    header.schema_version = kStoreSchemaVersion;
    header.entries = entries;
    target = create_store(new_location, header);
    total = shapes;
  };
  const auto on_batch = [&](std::vector<StoredShape>&& batch) {
    target->add(batch);
    copied += batch.size();
    if (progress) progress(copied, total);
  };
  try {
    if (is_server_location(old_location))
      read_postgres_version_1(old_location, on_header, on_batch);
    else
      read_sqlite_version_1(old_location, on_header, on_batch);
  } catch (...) {
    if (target && !is_server_location(new_location)) {
      target.reset();
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm"})
        std::filesystem::remove(new_location + suffix, ec);
    }
    throw;
  }
  return copied;
}

}  // namespace shapeprint
