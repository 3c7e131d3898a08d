// Each subcommand lives in its own file and registers itself on the top-level app.
#pragma once

#include <CLI/CLI.hpp>

namespace shapeprint::cli {

void register_fingerprint_command(CLI::App& app);
void register_compare_command(CLI::App& app);
void register_exact_command(CLI::App& app);
void register_matrix_command(CLI::App& app);
void register_info_command(CLI::App& app);
void register_verify_command(CLI::App& app);
void register_db_command(CLI::App& app);
void register_embed_command(CLI::App& app);
void register_evaluate_command(CLI::App& app);
void register_overlap_command(CLI::App& app);
void register_align_command(CLI::App& app);
void register_fragments_command(CLI::App& app);
void register_duplicates_command(CLI::App& app);
void register_serve_command(CLI::App& app);

}  // namespace shapeprint::cli
