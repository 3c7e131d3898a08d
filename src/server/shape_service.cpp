#include "shapeprint/server/shape_service.h"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/find_duplicates.h"
#include "shapeprint/applications/motion_json.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/plot/thumbnail.h"
#include "shapeprint/store/fingerprint_for_store.h"
#include "shapeprint/util/error.h"

namespace fs = std::filesystem;

namespace shapeprint {

struct ShapeService::Prepared {
  Fingerprint fingerprint;
  std::vector<Eigen::Vector3d> points;  ///< when asked for: what the 3-D view draws
};

namespace {

constexpr std::size_t kViewCacheShapes = 256;

/// The file types an upload may have. glTF is left out: a .gltf or .glb file may name other
/// files (its buffers and images), which would be read from the server's disk.
const std::vector<std::string> kUploadExtensions = {".ply", ".obj", ".off",  ".stl", ".3mf",
                                                    ".pcd", ".xyz", ".xyzn", ".pts", ".fp"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// The upload's file name reduced to a safe one: its last path component, characters outside
/// [A-Za-z0-9_.-] replaced, no leading dot, at most 100 characters before the extension.
/// Throws InputError for a type that cannot be uploaded.
std::string safe_file_name(const std::string& filename) {
  const std::string base = fs::path(filename).filename().string();
  const std::string extension = lower(fs::path(base).extension().string());
  if (std::find(kUploadExtensions.begin(), kUploadExtensions.end(), extension) ==
      kUploadExtensions.end())
    throw InputError(filename.empty() ? "the upload" : filename,
                     "not a file type serve takes (.ply, .obj, .off, .stl, .3mf, .pcd, .xyz, "
                     ".xyzn, .pts or .fp)");
  std::string stem = fs::path(base).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  while (!stem.empty() && stem.front() == '.') stem.erase(stem.begin());
  if (stem.size() > 100) stem.resize(100);
  if (stem.empty()) stem = "upload";
  return stem + extension;
}

/// Replaces every occurrence of `from` in `text`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); !from.empty() && at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

nlohmann::json flat(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) {
    out.push_back(p.x());
    out.push_back(p.y());
    out.push_back(p.z());
  }
  return out;
}

std::vector<Eigen::Vector3d> shingle_centres(const Fingerprint& fp) {
  std::vector<Eigen::Vector3d> out;
  if (!fp.has_locations) return out;
  for (const MinHashEntry& e : fp.entries) out.push_back(e.centre.cast<double>());
  return out;
}

/// Holds one of the upload slots for as long as it lives: waits up to `wait` for one to free,
/// then refuses (503) rather than queue without bound.
class UploadSlot {
 public:
  UploadSlot(std::mutex& mutex, std::condition_variable& freed, std::size_t& running,
             std::size_t limit, std::chrono::duration<double> wait)
      : mutex_(mutex), freed_(freed), running_(running) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!freed_.wait_for(lock, wait, [&] { return running_ < limit; }))
      throw ServiceError(503, "busy: " + std::to_string(running_) +
                                  " uploads are being fingerprinted; try again shortly");
    ++running_;
  }
  ~UploadSlot() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    freed_.notify_one();
  }
  UploadSlot(const UploadSlot&) = delete;
  UploadSlot& operator=(const UploadSlot&) = delete;

 private:
  std::mutex& mutex_;
  std::condition_variable& freed_;
  std::size_t& running_;
};

}  // namespace

ShapeService::ShapeService(std::unique_ptr<FingerprintStore> store, ServiceOptions options)
    : store_(std::move(store)), options_(std::move(options)) {
  std::string pattern = (fs::temp_directory_path() / "shapeprint-serve-XXXXXX").string();
  if (!mkdtemp(pattern.data()))
    throw InputError(pattern, "cannot create the server's temporary folder");
  scratch_ = pattern;
}

ShapeService::~ShapeService() {
  std::error_code ignored;
  fs::remove_all(scratch_, ignored);
}

const std::vector<ShapeRecord>& ShapeService::records() {
  if (!records_) records_ = store_->list();
  return *records_;
}

ShapeRecord ShapeService::record_named(const std::string& name) {
  const std::lock_guard<std::mutex> lock(store_mutex_);
  for (const ShapeRecord& r : records())
    if (r.name == name) return r;
  throw ServiceError(404, "no shape named '" + name + "' in " + store_->location());
}

StoredShape ShapeService::load_named(const std::string& name) {
  const ShapeRecord record = record_named(name);
  const std::lock_guard<std::mutex> lock(store_mutex_);
  std::vector<StoredShape> loaded = store_->load({record.id});
  if (loaded.empty())
    throw ServiceError(404, "no shape named '" + name + "' in " + store_->location());
  return std::move(loaded.front());
}

void ShapeService::changed() {
  records_.reset();
  map_cache_.reset();
}

std::vector<Eigen::Vector3d> ShapeService::view_points(const StoredShape& shape) {
  {
    const std::lock_guard<std::mutex> lock(view_mutex_);
    const auto it = view_cache_.find(shape.record.name);
    if (it != view_cache_.end()) return it->second.points;
  }
  ViewPoints view{shingle_centres(shape.fingerprint), "shingle centres"};
  // The mesh it was added from, when it is still there: the stored record names it, never the
  // request.
  std::error_code error;
  if (!shape.record.source.empty() && fs::is_regular_file(shape.record.source, error) &&
      !is_fingerprint_file(shape.record.source)) {
    try {
      const Surface surface = normalized(read_surface(shape.record.source, options_.read),
                                         store_->header().normalization);
      view = {vertex_sample(surface, options_.max_view_points), "mesh"};
    } catch (const Error&) {
      // Changed or unreadable since it was added: the stored centres still show the shape.
    }
  }
  const std::lock_guard<std::mutex> lock(view_mutex_);
  if (view_cache_.size() >= kViewCacheShapes) view_cache_.clear();
  view_cache_[shape.record.name] = view;
  return view.points;
}

std::string ShapeService::view_source(const std::string& name) {
  const std::lock_guard<std::mutex> lock(view_mutex_);
  const auto it = view_cache_.find(name);
  return it == view_cache_.end() ? "" : it->second.from;
}

ShapeService::Prepared ShapeService::fingerprint_upload(const Upload& upload, bool points) {
  const std::string file_name = safe_file_name(upload.filename);
  if (upload.content.empty()) throw InputError(upload.filename, "the upload is empty");
  const UploadSlot slot(uploads_mutex_, upload_freed_, uploads_running_,
                        options_.max_concurrent_uploads,
                        std::chrono::duration<double>(options_.upload_wait_seconds));
  std::size_t number = 0;
  {
    const std::lock_guard<std::mutex> lock(uploads_mutex_);
    number = next_upload_++;
  }
  const fs::path folder = fs::path(scratch_) / std::to_string(number);
  fs::create_directory(folder);
  const std::string path = (folder / file_name).string();
  struct Cleanup {
    fs::path folder;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(folder, ignored);
    }
  } cleanup{folder};
  {
    std::ofstream out(path, std::ios::binary);
    out.write(upload.content.data(), static_cast<std::streamsize>(upload.content.size()));
    if (!out) throw InputError(path, "cannot write the upload to the server's temporary folder");
  }
  try {
    Prepared p;
    if (is_fingerprint_file(path)) {
      p.fingerprint = fingerprint_for_store(path, *store_, options_.read);
      return p;
    }
    const Surface surface = read_surface(path, options_.read);
    p.fingerprint = fingerprint_for_store(surface, *store_);
    p.fingerprint.name = fs::path(file_name).stem().string();
    if (points)
      p.points = vertex_sample(normalized(surface, store_->header().normalization),
                               options_.max_view_points);
    return p;
  } catch (const InputError& e) {
    // The client knows its file by its own name, not by the server's temporary path.
    throw InputError(upload.filename,
                     replaced(replaced(e.what(), path + ": ", ""), path, upload.filename),
                     e.kind());
  }
}

ShapeService::Prepared ShapeService::prepare(const ShapeRef& ref, bool points) {
  if (ref.upload) return fingerprint_upload(*ref.upload, points);
  if (ref.name.empty()) throw std::invalid_argument("give a file to upload or a stored name");
  StoredShape stored = load_named(ref.name);
  Prepared p;
  if (points) p.points = view_points(stored);
  p.fingerprint = std::move(stored.fingerprint);
  return p;
}

nlohmann::json ShapeService::shapes(std::size_t offset, std::size_t limit) {
  const std::lock_guard<std::mutex> lock(store_mutex_);
  const std::vector<ShapeRecord>& all = records();
  nlohmann::json list = nlohmann::json::array();
  const std::size_t end = limit == 0 ? all.size() : std::min(all.size(), offset + limit);
  for (std::size_t i = std::min(offset, all.size()); i < end; ++i)
    list.push_back({{"name", all[i].name},
                    {"label", all[i].label},
                    {"source", all[i].source},
                    {"shingles", all[i].shingles}});
  return {{"total", all.size()}, {"offset", offset}, {"shapes", list}};
}

nlohmann::json ShapeService::shape(const std::string& name) {
  const StoredShape s = load_named(name);
  const StoreHeader& h = store_->header();
  nlohmann::json out = to_json(s.record);
  out["parameters"] = to_json(h.params);
  out["normalization"] = to_string(h.normalization);
  out["entries"] = {{"form", to_string(h.entries)},
                    {"count", s.fingerprint.entries.size()},
                    {"key_bits", s.fingerprint.key_bits},
                    {"locations", s.fingerprint.has_locations},
                    {"distinct_signatures", s.fingerprint.num_distinct}};
  return out;
}

std::string ShapeService::thumbnail(const std::string& name, int size) {
  const std::vector<Eigen::Vector3d> points = view_points(load_named(name));
  if (points.empty())
    throw ServiceError(404, "'" + name + "': the store keeps no locations and its mesh is gone");
  return thumbnail_png(points, size);
}

nlohmann::json ShapeService::surface(const std::string& name) {
  const std::vector<Eigen::Vector3d> points = view_points(load_named(name));
  if (points.empty())
    throw ServiceError(404, "'" + name + "': the store keeps no locations and its mesh is gone");
  return {{"name", name}, {"from", view_source(name)}, {"points", flat(points)}};
}

nlohmann::json ShapeService::query(const ShapeRef& ref, const SearchOptions& options) {
  const Prepared q = prepare(ref, true);
  StoreSearch search;
  std::map<std::int64_t, Fingerprint> found;
  {
    const std::lock_guard<std::mutex> lock(store_mutex_);
    search = search_store(*store_, q.fingerprint, options);
    std::vector<std::int64_t> ids;
    for (const SearchHit& hit : search.hits) ids.push_back(hit.record.id);
    if (store_->header().entries != EntryForm::KeysOnly && !ids.empty())
      for (StoredShape& s : store_->load(ids)) found[s.record.id] = std::move(s.fingerprint);
  }
  const Fingerprint compared = store_->stored_form(q.fingerprint);
  nlohmann::json results = nlohmann::json::array();
  for (const SearchHit& hit : search.hits) {
    nlohmann::json r = to_json(hit);
    const auto it = found.find(hit.record.id);
    if (it != found.end() && compared.has_locations) {
      const OverlapCheck check = check_overlap(compared, it->second, nullptr, nullptr);
      std::vector<Eigen::Vector3d> matched;
      for (const MatchedShingle& m : check.consistent) matched.push_back(m.centre_b.cast<double>());
      r["verified"] = check.surface.overlap;
      // A motion is shown only where enough of the shapes verify it: below that it is as often
      // a twin pose as the right one, and a picture of it would read as an answer.
      r["transform"] = trusts_motion(check.surface) ? motion_to_json(check.surface.a_to_b)
                                                    : nlohmann::json(nullptr);
      r["matched"] = flat(matched);
    }
    results.push_back(std::move(r));
  }
  return {{"query", {{"name", q.fingerprint.name}, {"points", flat(q.points)}}},
          {"compared", search.compared},
          {"used_index", search.used_index},
          {"results", results}};
}

nlohmann::json ShapeService::overlap(const ShapeRef& a, const ShapeRef& b) {
  if (store_->header().entries == EntryForm::KeysOnly)
    throw InputError(store_->location(),
                     "a keys-only store keeps no shingle locations, which overlap needs");
  const Prepared pa = prepare(a, false), pb = prepare(b, false);
  const OverlapCheck check = check_overlap(store_->stored_form(pa.fingerprint),
                                           store_->stored_form(pb.fingerprint), nullptr, nullptr);
  return to_json(check, pa.fingerprint.name, pb.fingerprint.name);
}

nlohmann::json ShapeService::duplicates(double min_resemblance) {
  DuplicateOptions options;
  options.min_resemblance = min_resemblance;
  options.copy_resemblance = std::max(options.copy_resemblance, min_resemblance);
  const std::lock_guard<std::mutex> lock(store_mutex_);
  return to_json(find_duplicates(*store_, options));
}

nlohmann::json ShapeService::map() {
  const std::lock_guard<std::mutex> lock(store_mutex_);
  if (!map_cache_) {
    const ShapeSpace space = embed_collection(load_collection(*store_), {}, store_->location());
    nlohmann::json shapes = nlohmann::json::array();
    for (std::size_t i = 0; i < space.shapes.size(); ++i)
      shapes.push_back({{"name", space.shapes[i].name},
                        {"label", space.shapes[i].label},
                        {"x", space.xy(static_cast<Eigen::Index>(i), 0)},
                        {"y", space.xy(static_cast<Eigen::Index>(i), 1)}});
    map_cache_ = nlohmann::json{{"m", space.m}, {"shapes", shapes}};
  }
  return *map_cache_;
}

nlohmann::json ShapeService::add(const Upload& upload, const std::string& label) {
  const Prepared p = fingerprint_upload(upload, false);
  const std::lock_guard<std::mutex> lock(store_mutex_);
  for (const ShapeRecord& r : records())
    if (r.name == p.fingerprint.name)
      throw ServiceError(409, "'" + p.fingerprint.name + "' is already stored in " +
                                  store_->location() + "; remove it first");
  AddOptions options;
  options.label = label;
  const std::vector<ShapeRecord> stored =
      add_to_store(*store_, {p.fingerprint}, {"uploaded as " + upload.filename}, options);
  changed();
  return to_json(stored.at(0));
}

void ShapeService::remove(const std::string& name) {
  record_named(name);  // 404 for a name not stored
  const std::lock_guard<std::mutex> lock(store_mutex_);
  store_->remove({name});
  changed();
  const std::lock_guard<std::mutex> view_lock(view_mutex_);
  view_cache_.erase(name);
}

}  // namespace shapeprint
