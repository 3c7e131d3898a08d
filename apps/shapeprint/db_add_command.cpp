// shapeprint db add DB FILES...: fingerprints the files in parallel (or takes .fp files) and
// stores them all in one transaction: the whole batch, or nothing (with --keep-going: every file
// that could be fingerprinted, in one transaction).
#include <chrono>
#include <cstdio>
#include <memory>

#include "db_shared.h"
#include "shapeprint/io/read_labels.h"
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
  AddOptions options;
  options.label = c.label;
  if (!c.labels.empty()) options.labels = read_labels(c.labels);
  options.read = read_options_for(c.viewpoint);
  options.show_progress = !c.quiet;
  SkippedInputs skipped = skipped_on_stderr();
  const std::vector<ShapeRecord> added =
      add_to_store(*store, c.files, options, c.keep_going ? &skipped : nullptr);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!c.quiet)
    std::fprintf(stderr, "added %zu shapes to %s in %.1f s\n", added.size(),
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
  add_viewpoint_option(*sub, c->viewpoint);
  add_jobs_option(*sub, c->jobs);
  sub->add_flag("-q,--quiet", c->quiet, "no progress on stderr");
  sub->add_flag("--keep-going", c->keep_going,
                "store every file that can be fingerprinted (in one transaction), name each other "
                "one with its reason on stderr, and exit with status 1 at the end (default: one "
                "bad file stores nothing)");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
