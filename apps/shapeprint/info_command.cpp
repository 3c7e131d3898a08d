// shapeprint info X.fp: header and summary of a fingerprint file. shapeprint info SHAPE: what a
// mesh or scan file holds, and the parts of a file with several objects (glTF, 3MF).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/format.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct InfoCommand {
  std::string path;
  bool json = false;
  bool entries = false;
};

void print_scale(const Fingerprint& fp) {
  const FingerprintParams& p = fp.params;
  std::printf("-- scale rho = %.6g\n", p.shingles.rho);
  std::printf("entries         %s\n", to_string(entry_form(fp)).c_str());
  std::printf("area            %.6g\n", fp.area);
  std::printf("shingles        %llu (%llu distinct signatures)\n",
              static_cast<unsigned long long>(fp.num_shingles),
              static_cast<unsigned long long>(fp.num_distinct));
  std::printf("delta, rho      %.6g, %.6g\n", p.sampling.delta, p.shingles.rho);
  if (p.sampling.method == Sampler::Repulsion)
    std::printf("sampler         repulsion (%d steps)\n", p.sampling.repulsion_iterations);
  else
    std::printf("sampler         %s\n", to_string(p.sampling.method).c_str());
  std::printf("measure         spacing %.6g, patches %.6g, cloud links x%.6g\n", p.measure.spacing,
              p.measure.patch_size, p.measure.cloud_link_factor);
  std::printf("shingle normal  radius %.6g\n", p.shingles.normal_radius);
  std::printf("spin image      %d x %d bins (beta: %s), %s, %s\n", p.spin.alpha_bins,
              p.spin.beta_bins, to_string(p.spin.beta).c_str(),
              p.signature.code == SignatureCode::SignProjections
                  ? (std::to_string(p.signature.projection_bits) + " sign-projection bits").c_str()
                  : (std::to_string(p.spin.bits_per_bin) + " bits per bin, step " +
                     significant(p.spin.bin_step))
                        .c_str(),
              p.shingles.flip_normals ? "normals flipped (complement)" : "normals as read");
  std::printf("rabin           k = %d, polynomial x^%d + 0x%llx\n", p.rabin.bits, p.rabin.bits,
              static_cast<unsigned long long>(p.rabin.polynomial));
  std::printf("min-hash        m = %d, seed %llu\n", p.m, static_cast<unsigned long long>(p.seed));
  std::printf("algorithm       %u%s\n", p.algorithm,
              p.algorithm == kAlgorithmVersion ? ""
                                               : " (an earlier pipeline: compare it only with "
                                                 "fingerprints of the same algorithm)");
}

/// The area of one part of a file's mesh.
double part_area(const MeshArrays& arrays, const MeshPart& part) {
  Surface piece;
  piece.vertices = arrays.vertices;
  const auto first = arrays.triangles.begin() + static_cast<std::ptrdiff_t>(part.first_triangle);
  piece.triangles.assign(first, first + static_cast<std::ptrdiff_t>(part.triangle_count));
  return mesh_area(piece);
}

void run_shape(const InfoCommand& c) {
  const Surface surface = read_surface(c.path);
  const bool mesh = !surface.is_point_cloud();
  MeshArrays arrays;
  if (mesh) arrays = read_mesh_arrays(c.path);
  nlohmann::json doc = {{"file", c.path},
                        {"kind", mesh ? "mesh" : "cloud"},
                        {"vertices", surface.vertices.size()},
                        {"triangles", surface.triangles.size()},
                        {"diagonal", bounding_box_diagonal(surface)}};
  if (mesh) doc["area"] = mesh_area(surface);
  doc["parts"] = nlohmann::json::array();
  for (const MeshPart& p : arrays.parts)
    doc["parts"].push_back(
        {{"name", p.name}, {"triangles", p.triangle_count}, {"area", part_area(arrays, p)}});
  if (c.json) {
    print_json(doc);
    return;
  }
  std::printf("file            %s\n", c.path.c_str());
  std::printf("%-15s %zu vertices, %zu triangles (after cleaning)\n", mesh ? "mesh" : "cloud",
              surface.vertices.size(), surface.triangles.size());
  if (mesh) std::printf("area            %.6g\n", doc["area"].get<double>());
  std::printf("diagonal        %.6g (principal-axes box)\n", doc["diagonal"].get<double>());
  if (arrays.parts.empty()) return;
  std::printf("parts           %zu\n", arrays.parts.size());
  for (const nlohmann::json& p : doc["parts"])
    std::printf("  %-30s %8zu triangles, area %.6g\n", p["name"].get<std::string>().c_str(),
                p["triangles"].get<std::size_t>(), p["area"].get<double>());
}

void run(const InfoCommand& c) {
  if (std::filesystem::path(c.path).extension() != ".fp") {
    run_shape(c);
    return;
  }
  const std::vector<Fingerprint> scales = read_fingerprint_scales(c.path);
  const std::uint32_t version = fingerprint_file_version(c.path);  // an older file's own
  if (c.json) {
    nlohmann::json out = to_json(scales, c.entries);
    out["format_version"] = version;
    print_json(out);
    return;
  }
  std::printf("file            %s (format version %u, %zu scale%s)\n", c.path.c_str(), version,
              scales.size(), scales.size() > 1 ? "s" : "");
  std::printf("shape           %s\n", scales[0].name.c_str());
  for (const Fingerprint& fp : scales) print_scale(fp);
}

}  // namespace

void register_info_command(CLI::App& app) {
  auto c = std::make_shared<InfoCommand>();
  CLI::App* sub = app.add_subcommand(
      "info", "show the header and summary of a fingerprint, or what a shape file holds");
  sub->add_option("file", c->path, ".fp file, or a mesh or scan (its size and parts)")->required();
  sub->add_flag("--json", c->json, "print the header (or the shape's summary) as JSON");
  sub->add_flag("--entries", c->entries, "with --json: include the m min-hash entries");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
