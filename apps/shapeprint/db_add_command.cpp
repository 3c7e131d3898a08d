// shapeprint db add DB FILES...: fingerprints the files in parallel (or takes .fp files) and
// stores them all in one transaction: the whole batch, or nothing (with --keep-going: every file
// that could be fingerprinted, in one transaction).
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shapeprint/io/read_labels.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/progress.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct AddCommand {
  std::string location;
  std::vector<std::string> files;
  std::string label, labels;
  std::vector<double> viewpoint;
  int jobs = 0;
  bool quiet = false;
  bool keep_going = false;
};

void run(const AddCommand& c) {
  auto threads = limit_threads(c.jobs);
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<FingerprintStore> store = open_store(c.location);
  store->require_writable();  // before fingerprinting what could not be stored
  const std::map<std::string, std::string> labels =
      c.labels.empty() ? std::map<std::string, std::string>{} : read_labels(c.labels);
  ReadOptions read;
  if (c.viewpoint.size() == 3)
    read.viewpoint = Eigen::Vector3d(c.viewpoint[0], c.viewpoint[1], c.viewpoint[2]);

  std::vector<StoredShape> shapes(c.files.size());
  std::vector<bool> failed(c.files.size(), false);
  SkippedInputs skipped;
  ProgressBar progress("fingerprinting", c.files.size(), !c.quiet && c.files.size() > 1);
  tbb::parallel_for(std::size_t{0}, c.files.size(), [&](std::size_t i) {
    StoredShape& s = shapes[i];
    auto skip = [&](const std::exception& e) {
      skipped.add(c.files[i], e.what());
      failed[i] = true;
      progress.advance();
    };
    try {
      s.fingerprint = fingerprint_for_store(c.files[i], *store, read);
    } catch (const InputError& e) {
      if (!c.keep_going) throw;
      return skip(e);
    } catch (const IncompatibleError& e) {
      if (!c.keep_going) throw;
      return skip(e);
    }
    s.record.name = s.fingerprint.name;
    s.record.source = c.files[i];
    auto it = labels.find(s.record.name);
    s.record.label = it != labels.end() ? it->second : c.label;
    progress.advance();
  });
  progress.finish();
  if (c.keep_going) {
    std::vector<StoredShape> good;
    for (std::size_t i = 0; i < shapes.size(); ++i)
      if (!failed[i]) good.push_back(std::move(shapes[i]));
    shapes = std::move(good);
  }
  if (!shapes.empty()) store->add(shapes);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!c.quiet)
    std::fprintf(stderr, "added %zu shapes to %s in %.1f s\n", shapes.size(),
                 store->location().c_str(), seconds);
  skipped.throw_if_any(c.files.size());
}

}  // namespace

void register_db_add_command(CLI::App& db) {
  auto c = std::make_shared<AddCommand>();
  CLI::App* sub = db.add_subcommand(
      "add", "fingerprint meshes/scans (or take .fp files) and store them in one transaction");
  add_db_argument(*sub, c->location);
  sub->add_option("files", c->files, "meshes, scans or .fp files")->required()->expected(1, -1);
  sub->add_option("--label", c->label, "class label for every file (unless --labels has one)");
  sub->add_option("--labels", c->labels,
                  "TSV with 'file' and 'class' columns; matched by file name without extension")
      ->check(CLI::ExistingFile);
  sub->add_option("--viewpoint", c->viewpoint,
                  "scanner position x y z: point-cloud normals are oriented towards it")
      ->expected(3);
  sub->add_option("-j,--jobs", c->jobs, "worker threads (0 = all cores)")->capture_default_str();
  sub->add_flag("-q,--quiet", c->quiet, "no progress on stderr");
  sub->add_flag("--keep-going", c->keep_going,
                "store every file that can be fingerprinted (in one transaction), name each other "
                "one with its reason on stderr, and exit with status 1 at the end (default: one "
                "bad file stores nothing)");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
