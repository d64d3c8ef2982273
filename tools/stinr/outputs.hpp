#pragma once
// The files a reconstruction writes besides its frames (all into the output folder being
// published): the loss history (loss.csv, loss.png), float arrays (recon.npy, motion.npy), a
// video of the frames (ffmpeg), and the INR's trajectories (trajectories.csv, .png).
#include <optional>
#include <string>
#include <vector>

#include "core/json.hpp"
#include "core/metrics.hpp"
#include "io/safe_output.hpp"

#include "pipeline/history.hpp"
#include "pipeline/inr_run.hpp"
#include "pipeline/result_json.hpp"

namespace stinr::cli {

// loss.csv: batch, iteration, seconds, data_residual, objective, psnr, ssim (the last two empty
// without a truth), held_out; loss.png: the objective, the data residual and the held-out loss
// on a log axis against the iteration, batches one after another.
// objective: the objective's name in the legend.
// kept_step: the step whose parameters are the result (the INR's validation), marked on the plot.
// warm_steps: the INR's warm start before step 0 (fitted to FISTA-TV's frames), shaded on the
// plot at negative steps; 0: none.
void write_loss(const std::string& dir, const std::vector<pipeline::LossPoint>& history, const std::string& objective,
                std::optional<int> kept_step = std::nullopt, int warm_steps = 0);

// BadInput unless format is mp4 or gif and ffmpeg is installed (checked before any work).
void check_video(const std::string& format);
// dir/recon.<format> from dir/frame_*.png at fps frames per second (mp4: H.264, sizes made
// even). Error(BadInput) with ffmpeg's own message when it fails.
constexpr double kVideoFps = 10;
void write_video(const std::string& dir, const std::string& format, int frames, double fps = kVideoFps);

// trajectories.csv (point, window: the frame's, frame, x, y, dx, dy in pixels from frame 0,
// on_object: in frame 0), one track per point through the whole video (pipeline/windows.hpp),
// and trajectories.png: the paths of the points on the object, coloured by time (blue first,
// yellow last), over the first frame in grey and the last in magenta.
void write_trajectories(const std::string& dir, const pipeline::InrResult& r);

// A region's PSNR for metrics files: null where the truth has no pixels of that region (a
// still scene has no moving ones), never a 0 that reads as a score; and as text, "-" there.
using pipeline::region_psnr;
std::string region_psnr_text(const RegionMetrics& r);

// Whether `name` is (or may be) one of the files a reconstruction writes into its folder: the
// frames, motion files, the arrays, loss, plan, trajectories, parameters, video, kMarker.
bool is_output_name(const std::string& name);

// Where an interrupted rerun over `out` puts its frames: OUT.partial (planned, as made_by's),
// when `out` holds a finished output it would replace; none when `out` is new, empty or itself
// partial frames (which the next frames replace). BadInput when OUT.partial is not made_by's.
std::optional<OutputFolder> plan_partial_folder(const OutputFolder& out, const std::vector<std::string>& inputs,
                                                const std::string& made_by);
// After a complete run: removes OUT.partial when it holds made_by's partial frames.
void remove_partial_folder(const OutputFolder& out, const std::string& made_by);

}  // namespace stinr::cli
