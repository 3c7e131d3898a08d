// What `shapeprint serve` answers, without HTTP: one store opened once, searched, compared and
// changed by the same workflow functions as the CLI and Python (applications/), each answer the
// JSON the API sends. Safe to call from many threads.
#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "shapeprint/applications/shape_space.h"
#include "shapeprint/applications/shape_store.h"

namespace shapeprint {

/// A request the service refuses: `status` is the HTTP status that fits (404 a name not stored,
/// 503 too busy); the message is one line.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// A file sent by a client: its name (only its extension and a cleaned stem are used) and bytes.
struct Upload {
  std::string filename;
  std::string content;
};

/// A shape a request names: a stored name or an upload.
struct ShapeRef {
  std::string name;              ///< a stored shape, when `upload` is unset
  std::optional<Upload> upload;  ///< a mesh, scan or .fp file
};

struct ServiceOptions {
  /// Uploads fingerprinted at once (fingerprinting uses every core); more wait for a turn.
  std::size_t max_concurrent_uploads = 2;
  /// How long an upload waits for its turn before it is refused with 503 (busy).
  double upload_wait_seconds = 30;
  /// Points sent for a shape in the 3-D view (every k-th vertex of its mesh).
  std::size_t max_view_points = 6000;
  ReadOptions read;  ///< for uploaded point clouds
};

class ShapeService {
 public:
  /// Takes the opened store; keeps private temporary files in a folder of its own (removed on
  /// destruction).
  explicit ShapeService(std::unique_ptr<FingerprintStore> store, ServiceOptions options = {});
  ~ShapeService();
  ShapeService(const ShapeService&) = delete;
  ShapeService& operator=(const ShapeService&) = delete;

  /// {"total", "offset", "shapes": [{name, label, source, shingles}]}: `limit` shapes from
  /// `offset` in the store's order (every shape when limit is 0).
  nlohmann::json shapes(std::size_t offset, std::size_t limit);
  /// {name, label, source, shingles, area, parameters: {...}, entries: {form, count, ...}}.
  nlohmann::json shape(const std::string& name);
  /// A PNG of the stored shape (its mesh when the source file can still be read, else its
  /// shingle centres), `size` pixels square.
  std::string thumbnail(const std::string& name, int size = 240);
  /// {"name", "from": "mesh"|"shingle centres", "points": [x, y, z, ...]} in the frame its
  /// fingerprint was made in (normalised as the store asks).
  nlohmann::json surface(const std::string& name);

  /// The stored shapes most resembling `query`: {"query": {name, points}, "compared",
  /// "used_index", "results": [{name, resemblance, matches, label, source} — what `db query
  /// --json` lists — plus, when the store keeps locations, verified (share of the m min-hashes
  /// one rigid motion explains), transform (4 x 4 rows taking the query onto the result, both
  /// in the store's frames; null when no motion was verified) and matched (the result's
  /// consistent matched shingle centres, flat)]}.
  nlohmann::json query(const ShapeRef& query, const SearchOptions& options);
  /// What `overlap --json` prints for two shapes compared through their fingerprints (no ICP).
  nlohmann::json overlap(const ShapeRef& a, const ShapeRef& b);
  /// What `duplicates --db --json` prints for the store at `min_resemblance`.
  nlohmann::json duplicates(double min_resemblance);
  /// {"m", "shapes": [{name, label, x, y}]}: classical MDS of 1 - r (paper, Figure 10).
  nlohmann::json map();
  /// Adds an uploaded shape named after its file with `label`; its record as `shape` gives it.
  /// A bad upload stores nothing.
  nlohmann::json add(const Upload& upload, const std::string& label);
  void remove(const std::string& name);

  const FingerprintStore& store() const { return *store_; }

 private:
  struct Prepared;  // a fingerprint and, when asked for, the points the 3-D view draws
  struct ViewPoints {
    std::vector<Eigen::Vector3d> points;
    std::string from;  // "mesh" or "shingle centres"
  };
  Prepared prepare(const ShapeRef& ref, bool points);
  Prepared fingerprint_upload(const Upload& upload, bool points);
  const std::vector<ShapeRecord>& records();  // under store_mutex_
  ShapeRecord record_named(const std::string& name);
  StoredShape load_named(const std::string& name);
  std::vector<Eigen::Vector3d> view_points(const StoredShape& shape);
  std::string view_source(const std::string& name);
  void changed();  // under store_mutex_, after a write: caches dropped

  std::unique_ptr<FingerprintStore> store_;
  ServiceOptions options_;
  std::string scratch_;  // private temporary folder
  std::mutex store_mutex_;
  std::optional<std::vector<ShapeRecord>> records_;  // under store_mutex_
  std::optional<nlohmann::json> map_cache_;          // under store_mutex_
  std::mutex uploads_mutex_;
  std::condition_variable upload_freed_;
  std::size_t uploads_running_ = 0, next_upload_ = 0;  // under uploads_mutex_
  std::mutex view_mutex_;
  std::map<std::string, ViewPoints> view_cache_;  // under view_mutex_
};

}  // namespace shapeprint
