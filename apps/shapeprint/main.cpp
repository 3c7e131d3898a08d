// shapeprint: probabilistic fingerprints of 3D shapes (Mitra, Guibas, Giesen, Pauly, SGP 2006).
#include <cstdio>
#include <exception>

#include "commands.h"
#include "shapeprint/util/error.h"
#include "shapeprint/version.h"

namespace {

/// The exit status of an error (README, "Exit status"): 1 for anything else, such as inputs left
/// out by --keep-going or a failed fit.
int exit_status(shapeprint::ErrorKind kind) {
  switch (kind) {
    case shapeprint::ErrorKind::Parameter:
      return 2;
    case shapeprint::ErrorKind::MissingFile:
      return 3;
    case shapeprint::ErrorKind::UnreadableFile:
      return 4;
    case shapeprint::ErrorKind::MalformedInput:
      return 5;
    case shapeprint::ErrorKind::Resource:
      return 6;
    case shapeprint::ErrorKind::Incompatible:
      return 7;
    case shapeprint::ErrorKind::Store:
      return 8;
  }
  return 1;
}

int report(const std::exception& e, int status) {
  std::fprintf(stderr, "shapeprint: error: %s\n", e.what());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shapeprint: probabilistic fingerprints of 3D shapes, and their resemblance"};
  app.set_version_flag("--version", shapeprint::version_line(), "print the version and exit");
  app.require_subcommand(1);
  // One line, in the form of every other error (CLI11 adds a second line by default).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "shapeprint: error: " + std::string(e.what()) + " (see --help)\n";
  });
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
  shapeprint::cli::register_duplicates_command(app);
  shapeprint::cli::register_serve_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const shapeprint::Error& e) {
    return report(e, exit_status(e.kind()));
  } catch (const std::invalid_argument& e) {
    return report(e, exit_status(shapeprint::ErrorKind::Parameter));
  } catch (const std::exception& e) {
    return report(e, 1);
  }
  return 0;
}
