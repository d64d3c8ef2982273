add_executable(stinr main.cpp app.cpp cmd_info.cpp cmd_selftest.cpp cmd_demo.cpp cmd_forward.cpp cmd_bench.cpp bench_tradeoff.cpp bench_kernels.cpp bench_scenes.cpp bench_shards.cpp bench_common.cpp cmd_eval.cpp cmd_simulate.cpp cmd_reconstruct.cpp reconstruct_output.cpp shard_files.cpp summary_file.cpp shard_run.cpp cmd_merge.cpp cmd_slurm.cpp slurm_jobs.cpp cmd_montage.cpp cmd_plan.cpp options.cpp method_flags.cpp checkpoint.cpp interrupt.cpp outputs.cpp prepare_flags.cpp progress.cpp bench_fftw.cpp)
target_link_libraries(stinr PRIVATE stinr_core CLI11::CLI11 ${CMAKE_DL_LIBS})
# The plugin is loaded at run time, but building stinr should build it too.
add_dependencies(stinr stinr_vulkan)
