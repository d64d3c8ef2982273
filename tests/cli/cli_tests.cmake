# Command-line tests: the interfaces checked from outside, exit codes, fallback, no half-written output.
set(EXPECT ${CMAKE_CURRENT_LIST_DIR}/expect.cmake)
set(T ${CMAKE_CURRENT_BINARY_DIR}/cli_tmp)
set(STINR $<TARGET_FILE:stinr>)
set(NO_DRIVER "VK_DRIVER_FILES=/nonexistent/stinr_no_icd.json|VK_ICD_FILENAMES=/nonexistent/stinr_no_icd.json")

function(stinr_cli_test name)
  cmake_parse_arguments(A "" "RC;OUT;ERR;FILES;ABSENT;CLEAN;ENV" "ARGS" ${ARGN})
  string(REPLACE ";" "|" args "${STINR};${A_ARGS}")
  set(defs -DARGS=${args} -DRC=${A_RC})
  foreach(k OUT ERR FILES ABSENT CLEAN ENV)
    if(DEFINED A_${k})
      list(APPEND defs "-D${k}=${A_${k}}")
    endif()
  endforeach()
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${EXPECT})
  set_tests_properties(cli_${name} PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}")
endfunction()

# The version and the commit it was built from (a hash, +dirty, or unknown outside a checkout).
stinr_cli_test(version ARGS --version RC 0 OUT "^stinr [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ([0-9a-f]+(\\+dirty)?|unknown)\\)")
# reconstruct --help: the options in groups, every method's from the library's table, and an example.
stinr_cli_test(reconstruct_help ARGS reconstruct --help RC 0
  OUT "Input and preprocessing:.*Method:.*--step-scale.*INR \\(--method inr\\):.*--lr-object.*UDN \\(--method udn\\):.*--udn-warm-start.*Output:.*Run control:.*Example")
stinr_cli_test(info_json ARGS info --json RC 0
  OUT "\"backend\": \"(vulkan|cpu)\".*\"devices\": \\[.*\"cpu_threads\": [1-9]")
stinr_cli_test(info_no_driver ARGS info --json RC 0 ENV "${NO_DRIVER}"
  OUT "\"backend\": \"cpu\"" ERR "running on the CPU backend")
stinr_cli_test(selftest_cpu_no_driver ARGS selftest --backend cpu RC 0 ENV "${NO_DRIVER}" OUT "PASS: 0 failure")
stinr_cli_test(selftest_json ARGS selftest --json RC 0
  OUT "\"kernels\": \\[.*\"adjoint\": \\[.*\"pass\": true\n}")
stinr_cli_test(usage_bad_backend ARGS selftest --backend metal RC 2)
# The chunked weight gradients give the same bits whatever the chunks per pass: one, three.
stinr_cli_test(grad_chunks_one ARGS selftest --backend vulkan --filter backward_weights RC 0
  ENV "STINR_VK_GRAD_CHUNKS=1" OUT "mlp_fused_backward_weights.*PASS: 0 failure")
stinr_cli_test(grad_chunks_three ARGS selftest --backend vulkan --filter backward_weights RC 0
  ENV "STINR_VK_GRAD_CHUNKS=3" OUT "mlp_fused_backward_weights.*PASS: 0 failure")
# The CPU reference's MLP kernels at each vector width the machine runs (4, 8 lanes; 16 where it
# has AVX-512, the default there): the same bits as lavapipe's.
stinr_cli_test(cpu_lanes_4 ARGS selftest --backend vulkan --filter mlp RC 0
  ENV "STINR_CPU_VECTOR_LANES=4" OUT "mlp_fused_backward_weights.*PASS: 0 failure")
stinr_cli_test(cpu_lanes_8 ARGS selftest --backend vulkan --filter mlp RC 0
  ENV "STINR_CPU_VECTOR_LANES=8" OUT "mlp_fused_backward_weights.*PASS: 0 failure")
stinr_cli_test(cpu_lanes_info ARGS info RC 0 ENV "STINR_CPU_VECTOR_LANES=4" OUT "device: +cpu_ref \\([0-9]+ threads, baseline, 4 lanes\\)")
stinr_cli_test(cpu_lanes_bad ARGS info RC 2 ENV "STINR_CPU_VECTOR_LANES=3" ERR "STINR_CPU_VECTOR_LANES='3': expected 4, 8 or 16")
stinr_cli_test(grad_chunks_bad ARGS selftest --backend vulkan --filter backward_weights RC 2
  ENV "STINR_VK_GRAD_CHUNKS=0" ERR "STINR_VK_GRAD_CHUNKS='0'")
stinr_cli_test(usage_no_subcommand ARGS RC 2)
stinr_cli_test(usage_unknown_device ARGS info --device no-such-gpu RC 2 ERR "not the requested device")
stinr_cli_test(bench_bad_repeats ARGS bench conv --repeats 0 RC 2)
stinr_cli_test(forward_missing_psf ARGS forward --psf ${T}/missing.tif --out ${T}/demo_bad RC 2
  ERR "missing.tif: no such file" ABSENT ${T}/demo_bad CLEAN ${T}/demo_bad)
stinr_cli_test(forward_bad_downsample ARGS forward --downsample 65 --out ${T}/demo_ds RC 2
  ERR "--downsample 65: must be an integer from 1 to 64" ABSENT ${T}/demo_ds CLEAN ${T}/demo_ds)
stinr_cli_test(forward_bad_bg ARGS forward --bg purple --out ${T}/demo_bg RC 2 ERR "--bg 'purple'" ABSENT ${T}/demo_bg
  CLEAN ${T}/demo_bg)
stinr_cli_test(forward ARGS forward --out ${T}/demo --size 96 128 RC 0 OUT "wrote" CLEAN ${T}/demo
  FILES "${T}/demo/measurement.png|${T}/demo/psf.png|${T}/demo/scene.png|${T}/demo/montage.png|${T}/demo/metrics.json")
# The main job at a size that takes seconds: every output, and one entry per method.
stinr_cli_test(demo ARGS demo --out ${T}/demo_inr --size 32 --frames 4 --iters 30 --preset tiny RC 0 CLEAN ${T}/demo_inr
  FILES "${T}/demo_inr/montage.png|${T}/demo_inr/trajectories.png|${T}/demo_inr/metrics.json|${T}/demo_inr/run.json"
  OUT "fista .*fista-avg .*inr ")
stinr_cli_test(demo_bad_preset ARGS demo --out ${T}/demo_bad2 --preset huge RC 2 ABSENT ${T}/demo_bad2)
# No Vulkan loader at all: libstinr_vulkan.so cannot load (as when libvulkan.so.1 is missing).
stinr_cli_test(info_no_loader ARGS info --json RC 0 ENV "STINR_VULKAN_PLUGIN=/nonexistent/libstinr_vulkan.so"
  OUT "\"backend\": \"cpu\".*\"devices\": \\[\\]" ERR "cannot load the Vulkan backend.*running on the CPU backend")
stinr_cli_test(vulkan_required_no_loader ARGS selftest --backend vulkan RC 4
  ENV "STINR_VULKAN_PLUGIN=/nonexistent/libstinr_vulkan.so" ERR "Vulkan backend requested")
# eval on the demo's pictures (the demo test makes them).
set_tests_properties(cli_forward PROPERTIES FIXTURES_SETUP demo_pictures)
stinr_cli_test(eval_identity ARGS eval --gt ${T}/demo/scene.png --rec ${T}/demo/scene.png --json RC 0
  OUT "\"psnr_mean\": 100,.*\"ssim_mean\": 1,.*\"frames\": \\[.*\"regions\".*\"moving\": \\{.*\"psnr\": null")
stinr_cli_test(eval_missing ARGS eval --gt ${T}/demo/scene.png --rec ${T}/no_such_dir RC 2 ERR "no_such_dir: no such file")
stinr_cli_test(eval_needs_gt ARGS eval --rec ${T}/demo/scene.png RC 2)
set_tests_properties(cli_eval_identity cli_eval_missing PROPERTIES FIXTURES_REQUIRED demo_pictures)
# simulate: the interface, and bad input refused before anything is written.
stinr_cli_test(simulate ARGS simulate --scene hydra --frames 3 --size 48 64 --photons 50 --seed 2 --out ${T}/sim RC 0
  CLEAN ${T}/sim FILES "${T}/sim/gt/frame_000.png|${T}/sim/gt/frame_002.png|${T}/sim/gt/motion_002.npy|${T}/sim/meas/frame_002.png|${T}/sim/psf.png|${T}/sim/manifest.json")
stinr_cli_test(simulate_zero_photons ARGS simulate --scene hydra --frames 3 --size 48 64 --photons 0 --seed 2 --out ${T}/sim0
  RC 2 ERR "--photons 0" ABSENT "${T}/sim0|${T}/sim0.partial")
stinr_cli_test(simulate_negative_photons ARGS simulate --scene hydra --frames 3 --size 48 64 --photons -5 --seed 2 --out ${T}/sim0
  RC 2 ERR "--photons -5" ABSENT ${T}/sim0)
stinr_cli_test(simulate_zero_frames ARGS simulate --scene duck --frames 0 --size 48 64 --photons 50 --seed 2 --out ${T}/sim0
  RC 2 ERR "--frames 0" ABSENT ${T}/sim0)
stinr_cli_test(simulate_unknown_scene ARGS simulate --scene dragon --frames 2 --size 48 64 --photons 50 --seed 2 --out ${T}/sim0
  RC 2 ERR "--scene 'dragon' does not exist; built-in scenes: hydra, duck, hand, static" ABSENT ${T}/sim0)
stinr_cli_test(simulate_psf_size ARGS simulate --scene hand --psf ${T}/demo/psf.png --frames 2 --size 48 64 --photons 50
  --seed 2 --out ${T}/sim0 RC 2 ERR "the PSF is 96x128 but the scene is 48x64" ABSENT ${T}/sim0)
set_tests_properties(cli_simulate_psf_size PROPERTIES FIXTURES_REQUIRED demo_pictures)
stinr_cli_test(simulate_scene_and_video ARGS simulate --scene hand --video ${T} --frames 2 --size 48 64 --photons 50
  --seed 2 --out ${T}/sim0 RC 2 ABSENT ${T}/sim0)
# reconstruct on the simulated hydra (the simulate test makes it).
set_tests_properties(cli_simulate PROPERTIES FIXTURES_SETUP sim_hydra)
stinr_cli_test(reconstruct_fista ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method fista --iters 15
  --out ${T}/rec --gt ${T}/sim/gt --metrics-json ${T}/rec.json RC 0 CLEAN ${T}/rec
  FILES "${T}/rec/frame_000.png|${T}/rec/frame_002.png|${T}/rec.json" ERR "it 15/15")
stinr_cli_test(reconstruct_fista_avg ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method fista-avg
  --window 2 --iters 10 --out ${T}/rec_avg RC 0 CLEAN ${T}/rec_avg FILES "${T}/rec_avg/frame_002.png")
stinr_cli_test(reconstruct_admm ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method admm --iters 12
  --out ${T}/rec_admm --gt ${T}/sim/gt --metrics-json ${T}/rec_admm.json RC 0 CLEAN ${T}/rec_admm
  FILES "${T}/rec_admm/frame_002.png|${T}/rec_admm.json" ERR "it 12/12" OUT "PSNR [0-9.]+ dB")
stinr_cli_test(reconstruct_wiener ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method wiener
  --lambda 0.5 --out ${T}/rec_wiener --metrics-json ${T}/rec_wiener.json RC 0 CLEAN ${T}/rec_wiener
  FILES "${T}/rec_wiener/frame_002.png|${T}/rec_wiener.json" OUT "wiener, 3 frame")
stinr_cli_test(reconstruct_udn ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method udn --iters 60
  --lr 0.01 --out ${T}/rec_udn --gt ${T}/sim/gt --metrics-json ${T}/rec_udn.json RC 0 CLEAN ${T}/rec_udn
  FILES "${T}/rec_udn/frame_002.png|${T}/rec_udn.json|${T}/rec_udn/loss.csv" ERR "udn frame 2. it 60/60" OUT "udn, 3 frame.*PSNR [0-9.]+ dB")
stinr_cli_test(reconstruct_udn_bad_preset ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method udn
  --preset paper --out ${T}/rec_bad RC 2 ERR "--preset 'paper': expected udn-small or udn-paper" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_udn_window ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method udn
  --window 2 --out ${T}/rec_bad RC 2 ERR "--window" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_lr_not_udn ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method fista
  --lr 0.1 --out ${T}/rec_bad RC 2 ERR "--lr" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_inr ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset tiny
  --iters 20 --out ${T}/rec_inr --gt ${T}/sim/gt --metrics-json ${T}/rec_inr.json RC 0 CLEAN ${T}/rec_inr
  FILES "${T}/rec_inr/frame_002.png|${T}/rec_inr/trajectories.csv|${T}/rec_inr/trajectories.png|${T}/rec_inr/motion_002.npy|${T}/rec_inr.json"
  ERR "it 20/20" OUT "PSNR [0-9.]+ dB")
set_tests_properties(cli_reconstruct_inr PROPERTIES FIXTURES_SETUP rec_inr)
# eval: the motion's endpoint error on the object when both folders hold motion fields.
stinr_cli_test(eval_motion ARGS eval --gt ${T}/sim/gt --rec ${T}/rec_inr --json RC 0
  OUT "\"motion_epe_px\": [0-9.e+-]+,\n  \"motion_epe_zero_px\": [0-9.e+-]+")
set_tests_properties(cli_eval_motion PROPERTIES FIXTURES_REQUIRED "sim_hydra;rec_inr")
# plan: the scene model from the data, with its evidence (the interface of the scene-model issue).
stinr_cli_test(plan_json ARGS plan --psf ${T}/sim/psf.png --meas ${T}/sim/meas --json RC 0
  OUT "\"solver\": \"(inr|fista|fista-avg)\",\n  \"motion\": (true|false),\n  \"channels\": 1,\n  \"window\": 3,\n  \"enc_max_freq\": [0-9]+,\n  \"object\": \\[.*\"motion_mlp\": .*\"max_steps\": [0-9]+,.*\"photons_estimate\": [0-9.]+,.*\"reasons\": \\[\n    \"mono")
stinr_cli_test(plan_text ARGS plan --psf ${T}/sim/psf.png --meas ${T}/sim/meas RC 0 OUT "photons at the brightest pixel.*solver: ")
stinr_cli_test(plan_missing ARGS plan --psf ${T}/missing.png --meas ${T}/sim/meas RC 2 ERR "missing.png: no such file")
# Raw Bayer input: the pattern and bit depth are checked before any file is read
# (tests/python/test_module.py demosaics numpy-written mosaics of every pattern).
stinr_cli_test(plan_bayer_bad ARGS plan --psf ${T}/missing.png --meas ${T}/sim/meas --bayer rgbg RC 2 ERR "--bayer 'rgbg': expected none, rggb")
stinr_cli_test(plan_bit_depth_bad ARGS plan --psf ${T}/missing.png --meas ${T}/sim/meas --bit-depth 20 RC 2 ERR "--bit-depth 20: expected 8 to 16 bits")
set_tests_properties(cli_plan_json cli_plan_text PROPERTIES FIXTURES_REQUIRED sim_hydra)
# --preset auto (the default): the plan printed first and written to OUT/plan.json.
stinr_cli_test(reconstruct_inr_auto ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --iters 30
  --out ${T}/rec_auto --gt ${T}/sim/gt --metrics-json ${T}/rec_auto.json RC 0 CLEAN ${T}/rec_auto ERR "plan: "
  FILES "${T}/rec_auto/plan.json|${T}/rec_auto/frame_002.png|${T}/rec_auto.json")
stinr_cli_test(reconstruct_inr_motion_off ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --iters 30
  --motion off --out ${T}/rec_still RC 0 CLEAN ${T}/rec_still FILES "${T}/rec_still/plan.json|${T}/rec_still/trajectories.csv")
stinr_cli_test(reconstruct_inr_bad_motion ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --motion maybe --out ${T}/rec_bad_motion RC 2 ERR "--motion 'maybe'" ABSENT ${T}/rec_bad_motion)
# --preset fast: a hash grid whose finest level the plan's noise level sets (said, and in the metrics).
stinr_cli_test(reconstruct_inr_fast ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset fast
  --iters 30 --out ${T}/rec_fast --gt ${T}/sim/gt --metrics-json ${T}/rec_fast.json --precision fp32 RC 0 CLEAN ${T}/rec_fast
  ERR "fast preset: a hash grid of finest level [0-9]+ cells a side" OUT "PSNR [0-9.]+ dB"
  FILES "${T}/rec_fast/frame_002.png|${T}/rec_fast.json")
stinr_cli_test(reconstruct_inr_grids ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset tiny
  --object-grid 12 --motion-grid 4 --lr-grid 0.02 --iters 10 --out ${T}/rec_grids --metrics-json ${T}/rec_grids.json RC 0
  CLEAN ${T}/rec_grids FILES "${T}/rec_grids/frame_002.png")
# --precision fp16: half-precision storage runs end to end (its bits: test_inr, the kernel check).
stinr_cli_test(reconstruct_inr_fp16 ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset tiny
  --iters 20 --precision fp16 --out ${T}/rec_fp16 --gt ${T}/sim/gt --metrics-json ${T}/rec_fp16.json RC 0 CLEAN ${T}/rec_fp16
  OUT "PSNR [0-9.]+ dB" FILES "${T}/rec_fp16/frame_002.png|${T}/rec_fp16.json")
stinr_cli_test(reconstruct_inr_bad_precision ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --precision fp8 --out ${T}/rec_fp8 RC 2 ERR "--precision 'fp8'.*expected fp32 or fp16" ABSENT ${T}/rec_fp8)
stinr_cli_test(reconstruct_inr_bad_grid ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --object-grid -3 --out ${T}/rec_bad_grid RC 2 ERR "--object-grid -3" ABSENT ${T}/rec_bad_grid)
set_tests_properties(cli_reconstruct_inr_auto cli_reconstruct_inr_motion_off cli_reconstruct_inr_bad_motion cli_reconstruct_inr_fast
  cli_reconstruct_inr_grids cli_reconstruct_inr_fp16 cli_reconstruct_inr_bad_precision cli_reconstruct_inr_bad_grid PROPERTIES FIXTURES_REQUIRED sim_hydra)
stinr_cli_test(reconstruct_inr_bad_preset ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --preset huge --out ${T}/rec_bad RC 2 ERR "--preset 'huge': expected auto" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_inr_bad_freq ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --enc-max-freq 6 --out ${T}/rec_bad RC 2 ERR "power of 2" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_inr_bad_ema ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --ema 1.5 --out ${T}/rec_bad RC 2 ERR "--ema 1.5: must be a finite number in" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_bad_mu ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method admm --mu2 0
  --out ${T}/rec_bad RC 2 ERR "--mu2 0: must be a finite number in \\(0" ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_bad_lambda ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method wiener
  --lambda -2 --out ${T}/rec_bad RC 2 ERR "--lambda" ABSENT ${T}/rec_bad)
stinr_cli_test(montage ARGS montage --rows 2 --out ${T}/montage.png ${T}/sim/gt/frame_000.png ${T}/sim/gt/frame_001.png
  ${T}/sim/meas/frame_000.png ${T}/sim/meas/frame_001.png RC 0 FILES "${T}/montage.png")
stinr_cli_test(montage_bad_rows ARGS montage --rows 3 --out ${T}/montage_bad.png ${T}/sim/gt/frame_000.png
  ${T}/sim/gt/frame_001.png RC 2 ERR "do not split into 3 rows" ABSENT ${T}/montage_bad.png)
stinr_cli_test(reconstruct_bad_method ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method magic
  --out ${T}/rec_bad RC 2 ABSENT ${T}/rec_bad)
stinr_cli_test(reconstruct_bad_tv ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method fista --tv -1
  --out ${T}/rec_bad RC 2 ERR "--tv" ABSENT ${T}/rec_bad)
# A PSF at twice the measurements' size (the demo's 96x128 for 48x64 frames) is resized to them.
stinr_cli_test(reconstruct_psf_size ARGS reconstruct --psf ${T}/demo/psf.png --meas ${T}/sim/meas --method fista --iters 3
  --out ${T}/rec_psf2 RC 0 CLEAN ${T}/rec_psf2 ERR "the PSF is 2x the measurements' size: box-downsampled by 2")
set_tests_properties(cli_reconstruct_fista cli_reconstruct_fista_avg cli_reconstruct_admm cli_reconstruct_wiener
  cli_reconstruct_udn cli_reconstruct_udn_bad_preset cli_reconstruct_udn_window cli_reconstruct_lr_not_udn cli_reconstruct_inr cli_reconstruct_inr_bad_preset cli_reconstruct_inr_bad_freq cli_reconstruct_bad_mu cli_reconstruct_bad_lambda cli_reconstruct_bad_method
  cli_reconstruct_bad_tv cli_montage cli_montage_bad_rows PROPERTIES FIXTURES_REQUIRED sim_hydra)
set_tests_properties(cli_reconstruct_psf_size PROPERTIES FIXTURES_REQUIRED "sim_hydra;demo_pictures")
# Options from a config file; an unknown key is refused.
file(WRITE ${T}/good.toml "[reconstruct]\nmethod = \"fista\"\niters = 4\n")
file(WRITE ${T}/bad.toml "[reconstruct]\nbogus_option = 3\n")
stinr_cli_test(config_file ARGS --config ${T}/good.toml reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas
  --out ${T}/rec_cfg RC 0 ERR "it 4/4" CLEAN ${T}/rec_cfg)
stinr_cli_test(config_unknown_key ARGS --config ${T}/bad.toml reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas
  --method fista --out ${T}/rec_cfg2 RC 2 ERR "bogus_option" ABSENT ${T}/rec_cfg2)
set_tests_properties(cli_config_file cli_config_unknown_key PROPERTIES FIXTURES_REQUIRED sim_hydra)
stinr_cli_test(bench_recon_bad_steps ARGS bench recon --steps 0 RC 2)
# Bad input and accidents as a user meets them (tests/cli/robustness.sh, docs/robustness.md):
# outputs that destroy nothing, strict options, no exit 0 with garbage, and checkpoint / SIGKILL /
# SIGINT / --resume ending bit-identical to an uninterrupted run on the CPU backend and lavapipe.
add_test(NAME cli_robustness COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/robustness.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/robust_tmp)
set_tests_properties(cli_robustness PROPERTIES ENVIRONMENT "${STINR_TEST_ENV};STINR_ROBUST_BACKENDS=cpu vulkan" TIMEOUT 2400)
# libFuzzer runs (tools/fuzz/run.sh): the loaders, checkpoint files through the resume reader, and command lines and config files through the
# whole CLI; a fresh corpus, a deterministic first pass (seed 1, a quarter of the runs) and a second bounded by
# time (FUZZ_SECONDS a target), so a busy machine runs fewer inputs instead of timing out. Skipped without clang++.
# The two CLI targets share one build of tools/stinr, so they run in one entry.
# The fuzz targets (tools/fuzz/CMakeLists.txt, an external project with clang) are built, once
# and incrementally, by the target stinr_fuzzers, which scripts/test.sh builds before ctest (not
# part of `all`: the demo and a user's build need no clang build of the CLI); without clang++
# there is no such target and the fuzz tests say they are skipped.
find_program(STINR_CLANGXX clang++)
if(STINR_CLANGXX)
  include(ExternalProject)
  ExternalProject_Add(stinr_fuzzers
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/tools/fuzz
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz/build
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${STINR_CLANGXX} -DSTINR_ROOT=${PROJECT_SOURCE_DIR} -DSTINR_CORE=$<TARGET_FILE:stinr_core>
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    EXCLUDE_FROM_ALL ON
    DEPENDS stinr_core)
endif()
foreach(target_runs fuzz_loaders:20000:fuzz_loaders "fuzz_options:10000:fuzz_options fuzz_checkpoint")
  string(REPLACE ":" ";" tr "${target_runs}")
  list(GET tr 0 fuzz_name)
  list(GET tr 1 fuzz_runs)
  list(GET tr 2 fuzz_targets)
  separate_arguments(fuzz_targets)
  add_test(NAME ${fuzz_name} COMMAND bash ${PROJECT_SOURCE_DIR}/tools/fuzz/run.sh ${CMAKE_BINARY_DIR} ${fuzz_runs} ${fuzz_targets})
  set_tests_properties(${fuzz_name} PROPERTIES TIMEOUT 2400 SKIP_REGULAR_EXPRESSION "clang\\+\\+ not installed")
endforeach()
# A Vulkan batch that does not finish in time: exit 4 with the device named, never SIGSEGV (the
# default INR path's crash: docs/robustness.md).
stinr_cli_test(vulkan_batch_timeout ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset tiny
  --iters 5 --device vulkan --out ${T}/rec_tmo RC 4 ENV "STINR_VK_TIMEOUT_S=0.000001" ERR "did not finish a batch" ABSENT ${T}/rec_tmo)
set_tests_properties(cli_vulkan_batch_timeout PROPERTIES FIXTURES_REQUIRED sim_hydra)
# Saturation: a sensor whose full scale is below the brightest pixels; the clipped values are
# named and left out of the loss (the scene-model issue's extremes).
stinr_cli_test(simulate_saturated ARGS simulate --scene hand --frames 3 --size 48 64 --photons 1e5 --full-well 6e4 --seed 1
  --out ${T}/sim_sat RC 0 CLEAN ${T}/sim_sat FILES "${T}/sim_sat/manifest.json")
set_tests_properties(cli_simulate_saturated PROPERTIES FIXTURES_SETUP sim_sat)
stinr_cli_test(reconstruct_saturated ARGS reconstruct --psf ${T}/sim_sat/psf.png --meas ${T}/sim_sat/meas --method fista
  --iters 10 --out ${T}/rec_sat --metrics-json ${T}/rec_sat.json RC 0 CLEAN ${T}/rec_sat
  ERR "warning: [0-9]+ measurement value\\(s\\) \\([0-9.]+%\\) are saturated.*left out of the loss")
stinr_cli_test(reconstruct_saturated_udn ARGS reconstruct --psf ${T}/sim_sat/psf.png --meas ${T}/sim_sat/meas --method udn
  --iters 30 --out ${T}/rec_sat_udn RC 0 CLEAN ${T}/rec_sat_udn FILES "${T}/rec_sat_udn/frame_002.png"
  ERR "warning: [0-9]+ measurement value\\(s\\) .*are saturated.*they are left out of the loss")
stinr_cli_test(plan_saturated ARGS plan --psf ${T}/sim_sat/psf.png --meas ${T}/sim_sat/meas --json RC 0
  OUT "\"saturated_values\": [1-9][0-9]*,.*saturated at the file's full scale: left out of the loss")
set_tests_properties(cli_reconstruct_saturated cli_reconstruct_saturated_udn cli_plan_saturated PROPERTIES FIXTURES_REQUIRED sim_sat)
stinr_cli_test(simulate_bad_full_well ARGS simulate --scene hand --frames 3 --size 48 64 --photons 50 --full-well -1
  --out ${T}/sim_bad RC 2 ERR "--full-well -1" ABSENT ${T}/sim_bad)
# The extremes (the scene-model issue): 1 and 1e5 photons, one frame, learning rates 1e-6 and
# 1, the encoding's top frequency at 2^15. Each has its expected outcome.
stinr_cli_test(simulate_1photon ARGS simulate --scene hydra --frames 6 --size 32 32 --photons 1 --seed 1 --out ${T}/sim_1ph
  RC 0 CLEAN ${T}/sim_1ph)
stinr_cli_test(simulate_1e5photons ARGS simulate --scene hydra --frames 6 --size 32 32 --photons 1e5 --seed 1 --out ${T}/sim_1e5
  RC 0 CLEAN ${T}/sim_1e5)
stinr_cli_test(simulate_1frame ARGS simulate --scene hand --frames 1 --size 32 32 --photons 50 --seed 1 --out ${T}/sim_1f
  RC 0 CLEAN ${T}/sim_1f)
set_tests_properties(cli_simulate_1photon cli_simulate_1e5photons cli_simulate_1frame PROPERTIES FIXTURES_SETUP sim_extremes)
# 1 photon: the plan calls it static (space-time TV close to one image); the INR forced on it
# still runs, finite.
stinr_cli_test(reconstruct_1photon_auto ARGS reconstruct --psf ${T}/sim_1ph/psf.png --meas ${T}/sim_1ph/meas --gt ${T}/sim_1ph/gt
  --method inr --iters 50 --out ${T}/rec_1ph RC 0 CLEAN ${T}/rec_1ph ERR "reconstructing with fista-st.*tv_time 16"
  OUT "reconstruct: inr \\(the plan ran fista-st\\), .*PSNR [0-9.]+ dB")
stinr_cli_test(reconstruct_1photon_inr ARGS reconstruct --psf ${T}/sim_1ph/psf.png --meas ${T}/sim_1ph/meas --gt ${T}/sim_1ph/gt
  --method inr --motion on --preset tiny --iters 30 --out ${T}/rec_1ph_inr RC 0 CLEAN ${T}/rec_1ph_inr OUT "PSNR [0-9.]+ dB"
  FILES "${T}/rec_1ph_inr/frame_005.png|${T}/rec_1ph_inr/motion_005.npy")
# 1e5 photons: bright frames, frame by frame.
stinr_cli_test(reconstruct_1e5photons_auto ARGS reconstruct --psf ${T}/sim_1e5/psf.png --meas ${T}/sim_1e5/meas --gt ${T}/sim_1e5/gt
  --method inr --out ${T}/rec_1e5 RC 0 CLEAN ${T}/rec_1e5 ERR "reconstructing with fista \\(frame by frame\\)" OUT "PSNR [0-9.]+ dB")
# One frame: nothing to move; the INR forced on it fits the one frame.
# A plan that picks a baseline says only what will run: its solver line is the last, no INR sizes.
stinr_cli_test(plan_static_inr_unused ARGS plan --psf ${T}/sim_1ph/psf.png --meas ${T}/sim_1ph/meas RC 0
  OUT "solver: space-time TV over each window[^\n]*the answer for a static scene[^\n]*\n?$")
stinr_cli_test(plan_1frame ARGS plan --psf ${T}/sim_1f/psf.png --meas ${T}/sim_1f/meas --json RC 0 OUT "\"motion\": false,.*one frame: no motion to model")
stinr_cli_test(reconstruct_1frame_inr ARGS reconstruct --psf ${T}/sim_1f/psf.png --meas ${T}/sim_1f/meas --method inr --motion on
  --preset tiny --iters 30 --out ${T}/rec_1f RC 0 CLEAN ${T}/rec_1f FILES "${T}/rec_1f/frame_000.png")
# Learning rates: 1e-6 barely moves but runs; 1 saturates the output, refused as a constant image
# (exit 3, nothing written).
stinr_cli_test(reconstruct_lr_tiny ARGS reconstruct --psf ${T}/sim_1e5/psf.png --meas ${T}/sim_1e5/meas --method inr --motion on
  --preset tiny --iters 30 --lr-object 1e-6 --lr-motion 1e-6 --out ${T}/rec_lr6 RC 0 CLEAN ${T}/rec_lr6)
stinr_cli_test(reconstruct_lr_one ARGS reconstruct --psf ${T}/sim_1e5/psf.png --meas ${T}/sim_1e5/meas --method inr --motion on
  --preset tiny --iters 60 --lr-object 1 --lr-motion 1 --out ${T}/rec_lr1 RC 3 ERR "reconstruction is constant.*nothing was written"
  ABSENT ${T}/rec_lr1)
# The encoding's top frequency at 2^15 cycles: finite, written.
stinr_cli_test(reconstruct_enc_2e15 ARGS reconstruct --psf ${T}/sim_1e5/psf.png --meas ${T}/sim_1e5/meas --method inr --motion on
  --preset tiny --iters 30 --enc-max-freq 32768 --out ${T}/rec_enc15 RC 0 CLEAN ${T}/rec_enc15 FILES "${T}/rec_enc15/frame_005.png")
set_tests_properties(cli_reconstruct_1photon_auto cli_reconstruct_1photon_inr cli_reconstruct_1e5photons_auto cli_plan_1frame cli_plan_static_inr_unused
  cli_reconstruct_1frame_inr cli_reconstruct_lr_tiny cli_reconstruct_lr_one cli_reconstruct_enc_2e15 PROPERTIES FIXTURES_REQUIRED sim_extremes)
# Validation and warm start (the INR's stop at the best held-out loss; FISTA-TV's frames first).
stinr_cli_test(reconstruct_inr_holdout ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr --preset tiny
  --iters 200 --holdout 0.2 --warm-start 20 --out ${T}/rec_hold --metrics-json ${T}/rec_hold.json RC 0 CLEAN ${T}/rec_hold
  ERR "warm start" FILES "${T}/rec_hold/frame_002.png|${T}/rec_hold.json")
stinr_cli_test(reconstruct_inr_bad_holdout ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method inr
  --holdout 0.9 --out ${T}/rec_hold_bad RC 2 ERR "--holdout 0.9" ABSENT ${T}/rec_hold_bad)
stinr_cli_test(reconstruct_fista_holdout ARGS reconstruct --psf ${T}/sim/psf.png --meas ${T}/sim/meas --method fista
  --holdout 0.1 --out ${T}/rec_hold_f RC 2 ERR "--holdout.*--method inr" ABSENT ${T}/rec_hold_f)
set_tests_properties(cli_reconstruct_inr_holdout cli_reconstruct_inr_bad_holdout cli_reconstruct_fista_holdout
  PROPERTIES FIXTURES_REQUIRED sim_hydra)
# End to end at the release's defaults (the plan, warm start, validation): pinned margins.
add_test(NAME cli_e2e_auto COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/e2e_auto.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/e2e_auto_tmp)
set_tests_properties(cli_e2e_auto PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" TIMEOUT 900 PASS_REGULAR_EXPRESSION "e2e_auto: passed")

# reconstruct's outputs (--save npy, --video, loss.csv/png, display) and preprocessing options
# (tests/cli/outputs.sh), contents checked with numpy when Debian's python3-numpy is there.
add_test(NAME cli_outputs COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/outputs.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/outputs_tmp)
set_tests_properties(cli_outputs PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" PASS_REGULAR_EXPRESSION "outputs: [0-9]+ passed, 0 failed")

# The include order of src/ (docs/architecture.md): no folder includes one above it.
add_test(NAME layers COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/layers.sh ${PROJECT_SOURCE_DIR}/src)

# bench kernels: the interface checked from outside (issue 12), small and on the CPU backend.
stinr_cli_test(bench_kernels_json ARGS bench kernels --json --size 16 --repeats 1 --device cpu RC 0
  OUT "\"backend\": \"cpu\",\n  \"device\": .*\"peak_gflops\": [0-9.e+]+,\n  \"peak_gbps\": [0-9.e+]+,\n  \"kernels\": \\[.*\"name\": \"mlp_fused_forward\",\n      \"shape\": .*\"seconds\": .*\"gflops\": .*\"gbps\": .*\"fraction_of_peak\": ")
stinr_cli_test(bench_step_json ARGS bench step --preset tiny --size 32 48 --steps 1 --device cpu --json RC 0
  OUT "\"preset\": \"tiny\",\n  \"backend\": \"cpu\",\n  \"device\": .*\"size\": \\[\n    32,\n    48\n  \\],\n  \"frames_per_step\": 2,\n  \"seconds_per_step\": [0-9.e+-]+,\n  \"flops_per_step\": [0-9.e+]+,\n  \"dispatches_per_step\": [0-9]+")
stinr_cli_test(bench_step_fp16 ARGS bench step --preset tiny --size 32 32 --steps 1 --device cpu --precision fp16 --json RC 0
  OUT "\"precision\": \"fp16\"")
stinr_cli_test(bench_step_bad_precision ARGS bench step --preset tiny --size 32 32 --precision bf16 RC 2 ERR "--precision 'bf16': expected fp32 or fp16")

# stinr bench scenes on one small case, its summary and resume, and its refusals (tests/cli/bench_scenes.sh).
add_test(NAME cli_bench_scenes COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_scenes.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/bench_scenes_tmp)
set_tests_properties(cli_bench_scenes PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" TIMEOUT 600 PASS_REGULAR_EXPRESSION "bench_scenes: passed")
# stinr bench tradeoff on one benchmark case: rows, Pareto front, summary, JSON, plot, refusals (tests/cli/bench_tradeoff.sh).
add_test(NAME cli_bench_tradeoff COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/bench_tradeoff.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/bench_tradeoff_tmp)
set_tests_properties(cli_bench_tradeoff PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" TIMEOUT 600 PASS_REGULAR_EXPRESSION "bench_tradeoff: passed")

# Shards and merge (tests/cli/shards.sh, docs/scale.md): the merged folder cmp-identical to one
# run, a killed shard resumed to the same bits, and every refusal of a merge that cannot be right.
add_test(NAME cli_shards COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/shards.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/shards_tmp)
set_tests_properties(cli_shards PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" TIMEOUT 600 PASS_REGULAR_EXPRESSION "shards: [0-9]+ passed, 0 failed")

# stinr slurm on a real one-node Slurm the test starts itself (tests/cli/slurm.sh, as root; exit
# 77, skipped, without root or Slurm's packages): a killed task and a time-limit signal, each
# resumed from its checkpoint, and the merged output cmp-identical to one process.
add_test(NAME cli_slurm COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/slurm.sh ${STINR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_tmp)
set_tests_properties(cli_slurm PROPERTIES ENVIRONMENT "${STINR_TEST_ENV}" TIMEOUT 900 SKIP_RETURN_CODE 77
                     PASS_REGULAR_EXPRESSION "slurm: [0-9]+ passed, 0 failed")
