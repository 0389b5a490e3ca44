// The subcommands of `lenswave`; each file adds one to the app.
#pragma once
#include <CLI/CLI.hpp>

#include "cli/arguments.h"

namespace lw::cli {

void add_filters(CLI::App& app);
void add_build(CLI::App& app);
void add_reconstruct(CLI::App& app);
void add_roi(CLI::App& app);
void add_bench(CLI::App& app);
void add_info(CLI::App& app);
void add_merge(CLI::App& app);
void add_verify(CLI::App& app);
void add_view(CLI::App& app);
void add_tile(CLI::App& app);
void add_contours(CLI::App& app);
void add_compress(CLI::App& app);
void add_curve(CLI::App& app);
void add_export(CLI::App& app);

}  // namespace lw::cli
