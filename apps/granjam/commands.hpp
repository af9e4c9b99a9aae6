// Each subcommand registers its options and the callback that runs it.
#pragma once

#include <CLI/CLI.hpp>

namespace granjam::cli {

void register_impact(CLI::App& app);
void register_simulate(CLI::App& app);
void register_bench(CLI::App& app);
void register_export(CLI::App& app);
void register_pack(CLI::App& app);
void register_info(CLI::App& app);
void register_analyze(CLI::App& app);
void register_reproduce(CLI::App& app);
void register_sweep(CLI::App& app);
void register_theory(CLI::App& app);
void register_import(CLI::App& app);

}  // namespace granjam::cli
