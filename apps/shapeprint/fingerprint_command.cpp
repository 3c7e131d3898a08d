// shapeprint fingerprint IN... [-o DIR]: one .fp file per input.
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct FingerprintCommand {
  std::vector<std::string> inputs;
  std::string output_dir;
  bool json = false;
  bool keep_going = false;
  std::string entries = "whole";
  ShapeOptions shape;
};

void run(const FingerprintCommand& c) {
  auto threads = limit_threads(c.shape.jobs);
  if (!c.output_dir.empty()) prepare_output_folder(c.output_dir);
  SkippedInputs skipped = skipped_on_stderr();
  const std::vector<BatchInput> made = fingerprint_shapes(
      c.inputs, c.shape.batch_options(), c.shape.read_options(), !c.shape.quiet,
      c.keep_going ? &skipped : nullptr, [&](const BatchParameters& p) { c.shape.report(p); });
  const EntryForm form = entry_form_from_string(c.entries);
  nlohmann::json written = nlohmann::json::array();
  for (std::size_t i = 0; i < made.size(); ++i) {
    std::vector<Fingerprint> scales = made[i].scales;
    if (scales.empty()) continue;  // skipped
    for (Fingerprint& scale : scales) scale = in_entry_form(scale, form);
    std::filesystem::path dir = c.output_dir.empty()
                                    ? std::filesystem::path(c.inputs[i]).parent_path()
                                    : std::filesystem::path(c.output_dir);
    const std::string path = (dir / (scales[0].name + ".fp")).string();
    write_fingerprint(scales, path);
    nlohmann::json summary = to_json(scales, false);
    summary["input"] = c.inputs[i];
    summary["output"] = path;
    written.push_back(summary);
    if (!c.json && !c.shape.quiet)
      std::fprintf(
          stderr, "%s -> %s (%llu shingles, %llu distinct%s)\n", c.inputs[i].c_str(), path.c_str(),
          static_cast<unsigned long long>(scales[0].num_shingles),
          static_cast<unsigned long long>(scales[0].num_distinct),
          scales.size() > 1 ? (", " + std::to_string(scales.size()) + " scales").c_str() : "");
  }
  if (c.json) print_json(written);
  skipped.throw_if_any(c.inputs.size());
}

}  // namespace

void register_fingerprint_command(CLI::App& app) {
  auto c = std::make_shared<FingerprintCommand>();
  CLI::App* sub = app.add_subcommand(
      "fingerprint", "compute the fingerprint of each mesh or scan, written as DIR/<name>.fp");
  sub->add_option("inputs", c->inputs,
                  "meshes (ply obj off stl gltf glb 3mf) or clouds (ply pcd xyz xyzn pts)")
      ->required();
  sub->add_option("-o,--output", c->output_dir, "output directory (default: next to each input)");
  sub->add_flag("--json", c->json, "print a JSON summary of the written fingerprints");
  sub->add_flag("--keep-going", c->keep_going,
                "fingerprint every input that can be: name each one that cannot, with its reason, "
                "on stderr, and exit with status 1 at the end (default: the first bad input "
                "stops the batch before anything is written)");
  sub->add_option("--entries", c->entries,
                  "what the file keeps of each entry: whole (44 bytes, 44 kB at m = 1000), "
                  "compact (16-bit keys and quantised shingle locations, 11 kB: every command) or "
                  "keys-only (2 kB: compare, matrix, query; nothing that needs locations)")
      ->capture_default_str()
      ->check(CLI::IsMember({"whole", "compact", "keys-only"}));
  add_shape_options(*sub, c->shape);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
