#include "shapeprint/applications/shape_store.h"

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include "shapeprint/util/parallel.h"
#include "shapeprint/util/progress.h"

namespace shapeprint {
namespace {

ShapeRecord record_for(const Fingerprint& fp, const std::string& source,
                       const AddOptions& options) {
  ShapeRecord r;
  r.name = fp.name;
  r.source = source;
  const auto it = options.labels.find(r.name);
  r.label = it != options.labels.end() ? it->second : options.label;
  r.shingles = fp.num_shingles;
  r.area = fp.area;
  return r;
}

/// Refuses labels that name none of `names`: a labels file for other files (or with the
/// extensions left on) would otherwise label nothing, silently.
void require_labels_name_some(const std::map<std::string, std::string>& labels,
                              const std::vector<std::string>& names, const std::string& what) {
  if (labels.empty() || names.empty()) return;
  for (const std::string& name : names)
    if (labels.count(name)) return;
  throw std::invalid_argument("the labels name none of the " + std::to_string(names.size()) + " " +
                              what + " (they are matched by file name without extension, " +
                              "such as '" + names.front() + "')");
}

/// Adds `shapes` in one transaction (none: nothing to do) and returns their records.
std::vector<ShapeRecord> store_all(FingerprintStore& store,
                                   const std::vector<StoredShape>& shapes) {
  if (!shapes.empty()) store.add(shapes);
  std::vector<ShapeRecord> out;
  for (const StoredShape& s : shapes) out.push_back(s.record);
  return out;
}

}  // namespace

StoreHeader make_store_header(const StoreRequest& request) {
  StoreHeader h;
  h.normalization = request.normalization;
  h.entries = request.entries;
  ParameterRequest r = effective_request(request.batch);
  const std::vector<double>& rhos = request.batch.rhos;
  if (rhos.size() > 1)
    throw std::invalid_argument("a database holds single-scale fingerprints: give one --rho");
  if (rhos.size() == 1) r.rho = rhos[0];
  if (h.normalization == Normalization::None && (!r.delta || !r.rho))
    throw std::invalid_argument(
        "without --normalize the database keeps absolute lengths: give --delta and --rho in the "
        "shapes' units, or choose --normalize diagonal|area for models in arbitrary units");
  h.params = resolve_parameters(r, 1.0);
  h.lsh_threshold = request.lsh_threshold;
  h.lsh = request.lsh_bands > 0
              ? LshBands{request.lsh_bands,
                         request.lsh_rows > 0 ? request.lsh_rows : h.params.m / request.lsh_bands}
              : choose_lsh_bands(h.params.m, request.lsh_threshold);
  return h;
}

nlohmann::json to_json(const ShapeRecord& r) {
  return {{"name", r.name},
          {"label", r.label},
          {"source", r.source},
          {"shingles", r.shingles},
          {"area", r.area}};
}

nlohmann::json to_json(const SearchHit& hit) {
  return {{"name", hit.record.name},
          {"resemblance", hit.resemblance},
          {"matches", hit.matches},
          {"label", hit.record.label},
          {"source", hit.record.source}};
}

StoreSearch search_store(FingerprintStore& store, const Fingerprint& query,
                         const SearchOptions& options) {
  const StoreQueryResult result =
      query_store(store, query, options.top, options.min_resemblance, options.method);
  std::vector<std::int64_t> ids;
  for (const Match& m : result.matches) ids.push_back(m.id);
  std::map<std::int64_t, ShapeRecord> records;
  for (StoredShape& s : store.load(ids)) records[s.record.id] = std::move(s.record);
  StoreSearch out;
  out.compared = result.compared;
  out.used_index = result.used_index;
  for (const Match& m : result.matches)
    out.hits.push_back({records.at(m.id), m.resemblance, m.matches});
  return out;
}

std::vector<ShapeRecord> add_to_store(FingerprintStore& store,
                                      const std::vector<std::string>& paths,
                                      const AddOptions& options, SkippedInputs* skipped) {
  store.require_writable();  // before fingerprinting what could not be stored
  std::vector<StoredShape> shapes(paths.size());
  std::vector<char> failed(paths.size(), 0);  // not vector<bool>: written by several threads
  ProgressBar progress("fingerprinting", paths.size(), options.show_progress && paths.size() > 1);
  parallel_for_first_error(paths.size(), [&](std::size_t i) {
    try {
      shapes[i].fingerprint = fingerprint_for_store(paths[i], store, options.read);
    } catch (const Error& e) {  // bad input, or parameters the store does not hold
      if (!skipped) throw;
      skipped->add(paths[i], e);
      failed[i] = 1;
    }
    if (!failed[i]) shapes[i].record = record_for(shapes[i].fingerprint, paths[i], options);
    progress.advance();
  });
  progress.finish();
  std::vector<StoredShape> good;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (!failed[i]) names.push_back(shapes[i].record.name), good.push_back(std::move(shapes[i]));
  require_labels_name_some(options.labels, names, "inputs");
  return store_all(store, good);
}

std::vector<ShapeRecord> add_to_store(FingerprintStore& store,
                                      const std::vector<Fingerprint>& fingerprints,
                                      const std::vector<std::string>& sources,
                                      const AddOptions& options) {
  std::vector<std::string> names;
  for (const Fingerprint& fp : fingerprints) names.push_back(fp.name);
  require_labels_name_some(options.labels, names, "inputs");
  std::vector<StoredShape> shapes;
  for (std::size_t i = 0; i < fingerprints.size(); ++i)
    shapes.push_back({record_for(fingerprints[i], i < sources.size() ? sources[i] : "", options),
                      fingerprints[i]});
  return store_all(store, shapes);  // the store checks each fingerprint against its parameters
}

Collection load_collection(FingerprintStore& store,
                           const std::map<std::string, std::string>& labels) {
  Collection c;
  c.m = store.header().params.m;
  const PackedFingerprints packed = store.load_keys({});  // in id order, as list()
  c.shapes = store.list();
  std::vector<std::string> names;
  for (const ShapeRecord& r : c.shapes) names.push_back(r.name);
  require_labels_name_some(labels, names, "stored shapes");
  for (ShapeRecord& r : c.shapes)
    if (auto it = labels.find(r.name); it != labels.end()) r.label = it->second;
  c.resemblance = resemblance_matrix(packed);
  return c;
}

std::vector<ResemblancePair> resemblance_block(FingerprintStore& store, StoreRange rows,
                                               StoreRange columns, double min_resemblance) {
  if (rows.second < rows.first || columns.second < columns.first)
    throw std::invalid_argument("a block's range ends before it starts");
  const std::vector<ShapeRecord> records = store.list();
  const auto cut = [&](StoreRange r) {
    return StoreRange{std::min(r.first, records.size()), std::min(r.second, records.size())};
  };
  rows = cut(rows);
  columns = cut(columns);
  // The keys of a range, row k holding the shape at position range.first + k.
  const auto keys_of = [&](StoreRange r) {
    std::vector<std::int64_t> ids;
    for (std::size_t i = r.first; i < r.second; ++i) ids.push_back(records[i].id);
    std::vector<std::size_t> row(r.second - r.first);
    PackedFingerprints packed =
        ids.empty() ? PackedFingerprints(store.header().params.m) : store.load_keys(ids);
    std::map<std::int64_t, std::size_t> row_of;
    for (std::size_t k = 0; k < packed.size(); ++k) row_of[packed.id(k)] = k;
    for (std::size_t k = 0; k < ids.size(); ++k) row[k] = row_of.at(ids[k]);
    return std::pair{std::move(packed), std::move(row)};
  };
  const auto row_side = keys_of(rows);
  // A diagonal block compares its keys with themselves: read once, not copied.
  std::optional<decltype(keys_of(columns))> other_side;
  if (columns != rows) other_side = keys_of(columns);
  const auto& [row_keys, row_index] = row_side;
  const auto& [column_keys, column_index] = other_side ? *other_side : row_side;
  const int m = store.header().params.m;
  std::vector<std::vector<ResemblancePair>> found(rows.second - rows.first);
  tbb::parallel_for(std::size_t{0}, found.size(), [&](std::size_t k) {
    const std::size_t i = rows.first + k;
    for (std::size_t j = std::max(columns.first, i + 1); j < columns.second; ++j) {
      const int matches = matching_keys(row_keys.keys(row_index[k]),
                                        column_keys.keys(column_index[j - columns.first]), m);
      const double r = static_cast<double>(matches) / m;
      if (r >= min_resemblance) found[k].push_back({records[i].name, records[j].name, r, matches});
    }
  });
  std::vector<ResemblancePair> out;
  for (auto& pairs : found) out.insert(out.end(), pairs.begin(), pairs.end());
  return out;
}

}  // namespace shapeprint
