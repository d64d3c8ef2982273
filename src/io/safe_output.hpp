#pragma once
// Outputs that cannot destroy anything. Every command that writes checks its output paths
// before any work (plan_output_folder / plan_output_file: BadInput naming the path and the
// reason), then publishes the finished folder by rename (publish_folder):
//   - a new folder is built in a temporary sibling and renamed into place when complete;
//   - an existing folder is replaced only if stinr made it (it holds kMarker) or it is empty,
//     or with force = true; it is first renamed aside, then deleted once the new one is in
//     place, so a kill at any moment leaves the old or the new output, never neither;
//   - never refused away by force: the current folder or any folder above it, an input file or
//     a folder holding one, an existing file where a folder is wanted, a symlink.
// Single files (metrics JSON, montages) must be absent or regular files; a symlink, FIFO or
// device is refused, and the file is written beside and renamed over it.
#include <functional>
#include <string>
#include <vector>

namespace stinr {

// The file stinr writes into each output folder: what made it (JSON: command, settings).
inline constexpr const char* kMarker = ".stinr-output";

struct OutputFolder {
  std::string path;     // normalised: no trailing slash
  bool replaces = false;  // an existing folder will be replaced
};

// Checks `out` against every rule above; `inputs` are the files and folders the command reads.
// Throws BadInput (nothing touched) when `out` may not be written. The messages name `flag`, and
// `force_flag` where there is one (empty: the command cannot replace a folder it did not make).
OutputFolder plan_output_folder(const std::string& out, const std::vector<std::string>& inputs, bool force,
                                const std::string& flag = "--out", const std::string& force_flag = "--force");

// Checks a single output file (given as `flag`, for the message): absent or a regular file, not an input, its folder writable.
// Returns the normalised path.
std::string plan_output_file(const std::string& flag, const std::string& path, const std::vector<std::string>& inputs);

// Builds the folder: write(tmp) fills a temporary sibling, `marker` (JSON text) is written
// into it as kMarker, and it replaces the planned folder. If anything throws, the temporary
// folder is removed and the old output is left as it was.
void publish_folder(const OutputFolder& out, const std::string& marker,
                    const std::function<void(const std::string& tmp)>& write);

// A folder a long command fills bit by bit and may come back to (a benchmark's cases): created
// with kMarker holding `marker` when absent or empty; reused when its kMarker says it was made by
// `made_by`; refused otherwise, and refused where plan_output_folder refuses (the current folder
// or above, an input, not a folder). Its files are written one by one, each by rename. Returns
// the normalised path.
std::string open_work_folder(const std::string& flag, const std::string& path, const std::string& made_by,
                             const std::vector<std::string>& inputs);

// Whether `path` lies inside the folder `folder` (both resolved as plan_output_folder does).
bool is_inside(const std::string& path, const std::string& folder);

// Throws BadInput when `path` exists and is not a regular file (a symlink, FIFO, device,
// folder): what write_text and write_png call before they rename over it.
void check_replaceable_file(const std::string& path);

}  // namespace stinr
