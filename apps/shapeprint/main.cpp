// shapeprint: probabilistic fingerprints of 3D shapes (Mitra, Guibas, Giesen, Pauly, SGP 2006).
#include <cstdio>
#include <exception>

#include "commands.h"
#include "shapeprint/version.h"

int main(int argc, char** argv) {
  CLI::App app{"shapeprint: probabilistic fingerprints of 3D shapes, and their resemblance"};
  app.set_version_flag("--version", shapeprint::version_line(), "print the version and exit");
  app.require_subcommand(1);
  shapeprint::cli::register_fingerprint_command(app);
  shapeprint::cli::register_compare_command(app);
  shapeprint::cli::register_exact_command(app);
  shapeprint::cli::register_matrix_command(app);
  shapeprint::cli::register_info_command(app);
  shapeprint::cli::register_verify_command(app);
  shapeprint::cli::register_db_command(app);
  shapeprint::cli::register_embed_command(app);
  shapeprint::cli::register_evaluate_command(app);
  shapeprint::cli::register_overlap_command(app);
  shapeprint::cli::register_align_command(app);
  shapeprint::cli::register_fragments_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shapeprint: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
