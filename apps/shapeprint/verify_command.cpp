// shapeprint verify ORIGINAL.fp SUSPECT: mesh authentication against a (fragile) fingerprint.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "shapeprint/applications/authenticate.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct VerifyCommand {
  std::string original, suspect, regions;
  bool json = false;
  bool vertices = false;
  int jobs = 0;
};

void run(const VerifyCommand& c) {
  auto threads = limit_threads(c.jobs);
  const Fingerprint original = read_fingerprint(c.original);
  const Surface suspect = read_surface(c.suspect);
  const Authentication a = authenticate(original, suspect);
  const RegionShares shares = region_shares(a.vertex_status);
  // Per-vertex output keeps the file's numbering, vertices that cleaning dropped included.
  const std::vector<RegionStatus> per_input_vertex = input_vertex_status(a.vertex_status, suspect);
  if (!c.regions.empty()) {
    // Green: unchanged; red: changed; grey: not covered by any winning shingle.
    Surface as_read;  // a mesh as its file has it, so that indices match the input's
    if (suspect.is_point_cloud()) {
      as_read = suspect;
    } else {
      MeshArrays arrays = read_mesh_arrays(c.suspect);
      as_read.vertices = std::move(arrays.vertices);
      as_read.triangles = std::move(arrays.triangles);
    }
    std::vector<Eigen::Vector3d> colours;
    for (RegionStatus s : per_input_vertex)
      colours.push_back(s == RegionStatus::Unchanged ? Eigen::Vector3d(0.1, 0.75, 0.2)
                        : s == RegionStatus::Changed ? Eigen::Vector3d(0.85, 0.1, 0.1)
                                                     : Eigen::Vector3d(0.6, 0.6, 0.6));
    write_surface(as_read, c.regions, colours);
  }
  const double unchanged = shares.unchanged, changed = shares.changed, unknown = shares.unknown;
  if (c.json) {
    nlohmann::json out = {{"original", c.original},
                          {"suspect", c.suspect},
                          {"resemblance", a.resemblance.resemblance},
                          {"matches", a.resemblance.matches},
                          {"m", a.resemblance.m},
                          {"unchanged_vertices", unchanged},
                          {"changed_vertices", changed},
                          {"unknown_vertices", unknown}};
    if (!c.regions.empty()) out["regions"] = c.regions;
    if (c.vertices) {
      std::vector<int> status;
      for (RegionStatus s : per_input_vertex) status.push_back(static_cast<int>(s));
      out["vertex_status"] = status;
    }
    print_json(out);
    return;
  }
  std::printf("%.4f\t(%d of %d min-hashes agree)\n", a.resemblance.resemblance,
              a.resemblance.matches, a.resemblance.m);
  std::printf("vertices: %.1f %% unchanged, %.1f %% changed, %.1f %% not covered\n",
              100 * unchanged, 100 * changed, 100 * unknown);
  if (!c.regions.empty()) std::printf("regions written to %s\n", c.regions.c_str());
}

}  // namespace

void register_verify_command(CLI::App& app) {
  auto c = std::make_shared<VerifyCommand>();
  CLI::App* sub = app.add_subcommand(
      "verify",
      "authenticate a mesh against a fingerprint of the original (make it with fingerprint "
      "--fragile): resemblance, and which regions are unchanged");
  sub->add_option("original", c->original, ".fp file of the original mesh")->required();
  sub->add_option("suspect", c->suspect, "the mesh to check")->required();
  sub->add_option("-o,--regions", c->regions,
                  "write the suspect with per-vertex colours: green unchanged, red changed, grey "
                  "not covered (PLY)");
  sub->add_flag("--json", c->json,
                "print {resemblance, matches, m, unchanged_vertices, changed_vertices, "
                "unknown_vertices} as JSON");
  sub->add_flag("--vertices", c->vertices,
                "with --json: vertex_status, one per vertex of the suspect file in its order (0 "
                "not covered, 1 unchanged, 2 changed)");
  add_jobs_option(*sub, c->jobs);
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
