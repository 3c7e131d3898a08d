// Making, filling and searching a shape store (what `db init`, `db add` and `db query` do):
// inputs fingerprinted under the store's parameters, results with their stored records.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/store/fingerprint_for_store.h"
#include "shapeprint/store/query_store.h"

namespace shapeprint {

/// What a new store is asked to hold.
struct StoreRequest {
  BatchOptions batch;  ///< lengths, presets, one rho at most
  Normalization normalization = Normalization::None;
  double lsh_threshold = 0.3;              ///< the resemblance the LSH banding is chosen for
  int lsh_bands = 0, lsh_rows = 0;         ///< an explicit banding (0: chosen for the threshold)
  EntryForm entries = EntryForm::Compact;  ///< what is kept of each fingerprint
};

/// The header of a new store. Without normalisation lengths must be given (the store keeps
/// absolute ones); normalised shapes have unit diagonal (or unit sqrt(area)), so relative
/// defaults refer to 1. Throws std::invalid_argument otherwise.
StoreHeader make_store_header(const StoreRequest& request);

struct SearchOptions {
  std::size_t top = 10;          ///< at most this many results
  double min_resemblance = 0.0;  ///< only results at least this resembling
  QueryMethod method = QueryMethod::Auto;
};

struct SearchHit {
  ShapeRecord record;
  double resemblance = 0.0;
  int matches = 0;  ///< agreeing min-hashes
};

struct StoreSearch {
  std::vector<SearchHit> hits;  ///< best first
  std::size_t compared = 0;     ///< fingerprints compared: LSH candidates, or all stored
  bool used_index = false;
};

/// The stored shapes most resembling `query` (a fingerprint under the store's parameters, e.g.
/// from fingerprint_for_store).
StoreSearch search_store(FingerprintStore& store, const Fingerprint& query,
                         const SearchOptions& options = {});

/// {name, label, source, shingles, area}: what `db list --json` prints for a shape.
nlohmann::json to_json(const ShapeRecord& record);
/// {name, resemblance, matches, label, source}: what `db query --json` prints for a result.
nlohmann::json to_json(const SearchHit& hit);

/// How shapes are added: labels by name (a labels file read with read_labels), else `label`.
struct AddOptions {
  std::string label;
  std::map<std::string, std::string> labels;
  ReadOptions read;            ///< for point clouds
  bool show_progress = false;  ///< a bar on stderr over the files
};

/// Fingerprints `paths` (meshes, scans or .fp files) in parallel under the store's parameters and
/// adds them in one transaction; returns the records stored, in the order of `paths`. Without
/// `skipped`, one bad file stores nothing; with it, every other file is stored. Checks first
/// that the store is writable, before any work; `options.labels` (if any) must name at least one
/// of the inputs fingerprinted (std::invalid_argument, nothing stored, otherwise).
std::vector<ShapeRecord> add_to_store(FingerprintStore& store,
                                      const std::vector<std::string>& paths,
                                      const AddOptions& options, SkippedInputs* skipped = nullptr);

/// Adds fingerprints already made with their sources (may be empty strings) in one transaction
/// (IncompatibleError, nothing stored, for one the store cannot hold); returns the records stored.
std::vector<ShapeRecord> add_to_store(FingerprintStore& store,
                                      const std::vector<Fingerprint>& fingerprints,
                                      const std::vector<std::string>& sources,
                                      const AddOptions& options);

/// Two stored shapes and their estimated resemblance.
struct ResemblancePair {
  std::string a, b;  ///< stored names, a before b in the store's order (list())
  double resemblance = 0.0;
  int matches = 0;  ///< agreeing min-hashes
};

/// Positions [first, second) in the store's order (list()).
using StoreRange = std::pair<std::size_t, std::size_t>;

/// One block of the collection's resemblance matrix, as a worker of `python3 -m
/// shapeprint.distributed matrix` computes it: the pairs of one shape at a position in `rows`
/// and one at a later position in `columns` whose estimated resemblance reaches
/// `min_resemblance`, ordered by those positions. The blocks of rows <= columns of a tiling give
/// every pair once. Only the two ranges' keys are read. Ranges are cut to the store's size;
/// std::invalid_argument for one that ends before it starts.
std::vector<ResemblancePair> resemblance_block(FingerprintStore& store, StoreRange rows,
                                               StoreRange columns, double min_resemblance);

/// Every stored shape and the estimated resemblance of every pair (what `embed` and `evaluate`
/// work on); `labels` (e.g. read_labels of a labels file) replace the stored labels of the shapes
/// they name (std::invalid_argument when they name none).
struct Collection {
  std::vector<ShapeRecord> shapes;
  std::vector<std::vector<double>> resemblance;
  int m = 0;
};
Collection load_collection(FingerprintStore& store,
                           const std::map<std::string, std::string>& labels = {});

}  // namespace shapeprint
