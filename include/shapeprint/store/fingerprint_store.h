// A shape database: fingerprints of a collection under parameters fixed when it was created,
// with an LSH banding index kept next to them (paper, Figure 2 and Section 5, "Database
// Classification and Retrieval"). Two backends with one schema (docs/database.md): an SQLite file
// (embedded, the default) and a PostgreSQL database (shared server), chosen by the location.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/retrieval/lsh_bands.h"
#include "shapeprint/retrieval/packed_fingerprints.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

/// 2: compact entries (16-bit keys, quantised locations) or keys only, 32-bit LSH buckets.
/// 1: whole .fp files and full keys (read by no build since; `db init` a new store and add the
/// files again).
constexpr int kStoreSchemaVersion = 2;

/// What is fixed at creation.
struct StoreHeader {
  int schema_version = kStoreSchemaVersion;
  FingerprintParams params;  ///< single scale; every stored fingerprint has exactly these
  Normalization normalization = Normalization::None;
  LshBands lsh;                ///< banding of the index
  double lsh_threshold = 0.3;  ///< the resemblance the banding was chosen for
  /// What is kept of each fingerprint (docs/database.md, "What a store keeps"): Compact (every
  /// function) or KeysOnly (query, list, embed, evaluate; nothing that needs locations).
  EntryForm entries = EntryForm::Compact;
};

/// A stored shape without its fingerprint.
struct ShapeRecord {
  std::int64_t id = 0;
  std::string name;    ///< unique in the store
  std::string source;  ///< the path it was added from
  std::string label;   ///< class label, may be empty
  std::uint64_t shingles = 0;
  double area = 0.0;  ///< after normalisation
};

struct StoredShape {
  ShapeRecord record;
  /// Added: any fingerprint with the store's parameters. Loaded: its stored form (stored_form).
  Fingerprint fingerprint;
};

/// The database failed: it cannot be opened or read, is locked, is not a shapeprint store, or
/// refuses a change (a name already stored, a name not stored). "<location>: <problem>".
class StoreError : public InputError {
 public:
  StoreError(const std::string& location, const std::string& problem)
      : InputError(location, problem, ErrorKind::Store) {}
};

class FingerprintStore {
 public:
  virtual ~FingerprintStore() = default;

  const StoreHeader& header() const { return header_; }
  const std::string& location() const { return location_; }

  /// Adds `shapes` in one transaction: all of them, or (on any error) none. Throws
  /// IncompatibleError for a fingerprint with other parameters, InputError for a name already
  /// stored. Waits for a concurrent writer rather than failing.
  virtual void add(const std::vector<StoredShape>& shapes) = 0;
  /// Removes the named shapes in one transaction; throws InputError (nothing removed) when a
  /// name is not stored.
  virtual void remove(const std::vector<std::string>& names) = 0;
  virtual std::vector<ShapeRecord> list() = 0;
  /// The shapes with these ids (all shapes when `ids` is empty), fingerprints decoded and checked.
  virtual std::vector<StoredShape> load(const std::vector<std::int64_t>& ids) = 0;
  /// The min-hash keys of the shapes with these ids (of every shape when `ids` is empty): what
  /// a query compares, without decoding whole fingerprints.
  virtual PackedFingerprints load_keys(const std::vector<std::int64_t>& ids) = 0;
  /// Ids of the shapes sharing at least one LSH bucket with `keys` (the stored index).
  virtual std::vector<std::int64_t> lsh_candidates(const std::vector<std::uint64_t>& keys) = 0;
  /// Every pair of stored shapes (smaller id first, in id order) that share a bucket in some
  /// band: the LSH self-join, run by the database over its index, so the fingerprints need not
  /// be loaded to find the pairs.
  virtual std::vector<std::pair<std::int64_t, std::int64_t>> lsh_pairs() = 0;

  /// Throws InputError naming the store when this process cannot change it (a read-only file or
  /// folder): checked by add and remove, and worth checking before long work that ends in one.
  virtual void require_writable() const {}

  /// Throws IncompatibleError naming the store when `fingerprint` cannot be stored or queried here.
  void require_compatible(const Fingerprint& fingerprint) const;

  /// What the store keeps of `fingerprint`, as load() returns it: its compact form, without
  /// locations in a keys-only store. Compare a query with stored shapes in this form.
  Fingerprint stored_form(const Fingerprint& fingerprint) const;
  /// The keys of stored_form(fingerprint): what load_keys() and lsh_candidates() compare.
  std::vector<std::uint64_t> stored_keys(const Fingerprint& fingerprint) const;

 protected:
  FingerprintStore(std::string location, StoreHeader header)
      : location_(std::move(location)), header_(std::move(header)) {}
  std::string location_;
  StoreHeader header_;
};

/// How a connection behaves.
struct StoreOptions {
  /// How long a writer waits for another one to finish before giving up with an InputError
  /// ("locked"). Adds hold the lock only while storing already computed fingerprints.
  double lock_timeout_seconds = 60.0;
};

/// True for a PostgreSQL connection URI (postgresql://, postgres://) or key=value DSN.
bool is_server_location(const std::string& location);

/// Creates an empty store; refuses (InputError) when one already exists there.
std::unique_ptr<FingerprintStore> create_store(const std::string& location,
                                               const StoreHeader& header,
                                               const StoreOptions& options = {});
/// Opens an existing store; InputError for a missing, corrupt or foreign file, another schema
/// version, an unreachable server.
std::unique_ptr<FingerprintStore> open_store(const std::string& location,
                                             const StoreOptions& options = {});

}  // namespace shapeprint
