#pragma once
// What `stinr reconstruct` writes into its output folder, and `stinr merge` for a run joined
// from shards: the frames (16-bit, one display scale for the whole video), the loss history,
// the plan, the run record, the INR's tracks, motion and parameters, the arrays and video asked
// for; a shard's folder (tools/stinr/shard_files.hpp) in place of these under --shard.
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/display.hpp"
#include "core/json.hpp"
#include "io/safe_output.hpp"
#include "method_flags.hpp"
#include "pipeline/reconstruct.hpp"
#include "prepare_flags.hpp"

namespace stinr::cli {

constexpr const char* kMadeBy = "stinr reconstruct";  // the maker its folders and metrics record

// The command's flags: the files and their preprocessing, the methods' options (the library's
// table), the outputs and the run control.
struct Flags {
  std::string psf, meas, method, out, device, gt, metrics;
  bool force = false, check_only = false;
  PrepareFlags prep;
  MethodFlags flags;  // every method's options (pipeline/option_table.hpp)
  std::optional<std::string> save, video;
  std::optional<double> display_gamma, display_clip, fps;
  std::optional<int> checkpoint_every;
  std::optional<std::string> shard;  // K/N: only shard K of N's windows (the INR), into a shard folder
  std::string summary, summary_out;  // --summary (a shard's) and --summary-out (--check-only's)
  std::optional<Json> summary_inputs;  // with --summary: the inputs' checksums the summary recorded
  std::string resumed_from;  // set by main() for `reconstruct --resume DIR`
};

// The outputs, planned before any work (refused, nothing touched): the folder, the folder an
// interrupted rerun's frames go to, and where the metrics file goes.
struct Outputs {
  OutputFolder out;
  std::optional<OutputFolder> partial;  // OUT.partial: an interrupted rerun's frames beside a finished OUT
  bool metrics_inside = false;          // the metrics file sits directly in OUT
};

// The files a result's folder gets beyond its frames, as the command line chose them.
struct FileChoices {
  bool npy = false;                 // --save npy
  std::optional<std::string> video; // --video mp4|gif
  double fps = 10;
  Display display;
};

// Into `tmp` (the folder being published): the frames as `shown` (display_frames of r.frames),
// the loss history and plot, plan.json, the INR's tracks, motion and parameters, and the arrays
// and video chosen.
void write_result_files(const std::string& tmp, const pipeline::Result& r, const Video& shown, const FileChoices& f);

// This process's peak resident memory so far (getrusage), in MiB: run.json's peak_memory_mib, for
// sizing a cluster job's memory.
double peak_memory_mib();

// The method and its options as given (the option table's text): run.json's options_given, a
// shard's and a summary's options.
Json given_json(const pipeline::Options& po);

// The run's record (OUT/run.json): the metrics' keys, the command line, the options as given,
// and each input file's checksum (FNV-1a 64 of its bytes and name; a folder's files in name order).
Json run_record(const Json& metrics, const pipeline::Options& po, const Flags& o);
// The inputs' part of it: psf, meas, gt and dark, each {path, fnv1a64}.
Json input_checksums(const Flags& o);

// The files of a finished run, published into outs.out; then its checkpoint and partial frames
// removed and the metrics written. `frames`: the video's length. Under --shard, the shard's
// folder (shard.json, its windows' arrays, its loss and run record) instead.
void write_result(const pipeline::Result& r, const pipeline::Options& po, const Backend& be, const Flags& o,
                  const Outputs& outs, const Display& display, int frames);

}  // namespace stinr::cli
