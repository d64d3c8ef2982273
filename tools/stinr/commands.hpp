#pragma once
// One function per subcommand: each registers its options on `app` and sets `exit_code`
// from its callback. Errors are thrown as stinr::Error and mapped to exit codes in main.cpp.
#include <CLI/CLI.hpp>

namespace stinr::cli {

void add_info(CLI::App& app, int& exit_code);
void add_selftest(CLI::App& app, int& exit_code);
void add_demo(CLI::App& app, int& exit_code);
void add_forward(CLI::App& app, int& exit_code);
void add_bench(CLI::App& app, int& exit_code);
void add_bench_tradeoff(CLI::App& bench, int& exit_code);  // bench_tradeoff.cpp
void add_bench_kernels(CLI::App& bench, int& exit_code);   // bench_kernels.cpp
void add_bench_scenes(CLI::App& bench, int& exit_code);    // bench_scenes.cpp
void add_bench_shards(CLI::App& bench, int& exit_code);    // bench_shards.cpp
void add_eval(CLI::App& app, int& exit_code);
void add_simulate(CLI::App& app, int& exit_code);
void add_reconstruct(CLI::App& app, int& exit_code);
void add_merge(CLI::App& app, int& exit_code);         // cmd_merge.cpp
void add_slurm(CLI::App& app, int& exit_code);         // cmd_slurm.cpp
void add_montage(CLI::App& app, int& exit_code);
void add_plan(CLI::App& app, int& exit_code);

}  // namespace stinr::cli
