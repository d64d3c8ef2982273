#pragma once
// One output policy for every path stinr writes (docs/robustness.md, "Outputs"). Every command
// plans its outputs before any work (plan_output_folder / plan_output_file: BadInput naming the
// path and the reason, nothing touched), then publishes each by rename:
//   - a folder is built in a temporary sibling and renamed into place when complete
//     (publish_folder); its kMarker records what made it and every file it holds;
//   - an existing folder or file is replaced only when it is stinr's own output of the same
//     kind (a folder: its kMarker names the same maker and lists every file in it; a file: its
//     "made_by" field or PNG Software text names the same maker), or when it is empty, or with
//     force = true;
//   - never, force or not: the current folder or a folder above it, the root, an input file, a
//     folder holding an input, a path inside an input folder, a symlink, FIFO or device, a file
//     where a folder is wanted or a folder where a file is wanted.
// A folder being replaced is renamed aside first and deleted once the new one is in place, so a
// kill at any moment leaves the old or the new output, never neither.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace stinr {

// The file stinr writes into each output folder (JSON): "made_by" (the command), its settings,
// and "files" (every file it wrote there, so that files someone added are noticed).
inline constexpr const char* kMarker = ".stinr-output";

struct OutputFolder {
  std::string path;       // normalised: no trailing slash
  bool replaces = false;  // an existing folder will be replaced
  std::string made_by;    // what publish_folder records as its maker ("stinr reconstruct", ...)
  std::string recovered;  // what recover_stale_outputs did first ("" when nothing)
  // The files of the folder being replaced as planned (relative path -> size and modification
  // time in nanoseconds): publish_folder refuses to replace it when any was added or changed since.
  std::map<std::string, std::pair<uintmax_t, int64_t>> seen;
};

// Checks `out` against every rule above for an output made by `made_by`; `inputs` are the files
// and folders the command reads. First, recover_stale_outputs(out) (below). Throws BadInput (nothing touched) when `out` may not be written.
// The messages name `flag`, and `force_flag` where there is one (empty: the command cannot
// replace what it did not make, and force must be false).
OutputFolder plan_output_folder(const std::string& out, const std::vector<std::string>& inputs, bool force,
                                const std::string& made_by, const std::string& flag = "--out",
                                const std::string& force_flag = "--force");

// The same for a single output file (`flag`, for the messages): absent, or a regular file that
// `made_by` wrote (or force); not an input, not inside an input folder; its folder writable.
// Returns the path.
std::string plan_output_file(const std::string& flag, const std::string& path, const std::vector<std::string>& inputs,
                             const std::string& made_by, bool force = false, const std::string& force_flag = "");

// plan_output_file's rules again just before the file is written (the plan was made before the
// work): a link, FIFO or folder there now, or a file that `made_by` did not write (unless
// force), is refused with BadInput naming `flag` and `path`.
void recheck_output_file(const std::string& flag, const std::string& path, const std::string& made_by, bool force);

// Why the existing folder `path` is not `made_by`'s own output (so that replacing it needs
// force), or "" when it is, or is empty, or is absent. Its own output: its kMarker names
// `made_by`, lists every file in it, and each file's CRC-32 is the one recorded when stinr wrote
// it (a file edited or replaced since is someone else's).
std::string not_own_folder(const std::string& path, const std::string& made_by);
// The maker an existing file records: a JSON object's "made_by", a PNG's Software text; "" when
// it records none (or cannot be read).
std::string file_made_by(const std::string& path);
// The maker and the "partial" flag a folder's kMarker records ("" and false without one).
struct FolderMarker {
  std::string made_by;
  bool partial = false;
};
FolderMarker folder_marker(const std::string& path);
// Removes the folder `path` that `made_by` wrote (its kMarker names it): only the files its
// marker lists (and the marker, and temporaries a killed stinr left), then the folder if nothing
// else is in it. Returns the files it kept (someone else's, added since), empty when it removed it all.
std::vector<std::string> remove_own_folder(const std::string& path, const std::string& made_by);

// Builds the folder: write(tmp) fills a temporary sibling, `marker` (a JSON object's text; its
// "made_by" defaults to out.made_by, "files" lists what write put there and "crc32" each one's
// checksum) is written into it as kMarker, and it replaces the planned folder, checked again
// first: a file added to it or changed since it was planned (out.seen) makes the publish refuse,
// naming it. If anything throws, the temporary folder is removed and the old output is left as
// it was.
void publish_folder(const OutputFolder& out, const std::string& marker,
                    const std::function<void(const std::string& tmp)>& write);

// A folder a long command fills bit by bit and may come back to (a benchmark's cases): created
// with kMarker holding `marker` when absent or empty; reused when its kMarker says it was made by
// `made_by`; refused otherwise, and refused where plan_output_folder refuses (the current folder
// or above, an input, not a folder). Its files are written one by one, each by rename. Returns
// the normalised path.
std::string open_work_folder(const std::string& flag, const std::string& path, const std::string& made_by,
                             const std::vector<std::string>& inputs);

// The lock of an output while a run writes it: OUT.lock, a file holding "stinr lock pid N",
// held with flock(2) for the life of this object (the kernel drops it when the process dies, so
// a killed run leaves no live lock) and removed at the end. BadInput naming the running process
// when another run holds it, or when OUT.lock is something stinr did not write.
class OutputLock {
 public:
  explicit OutputLock(const std::string& out);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Temporaries a killed run left beside `out` (OUT.stinr-new-PID, OUT.stinr-old-PID of a dead
// PID): when OUT is missing because the kill fell between publish_folder's two renames, the
// complete new output (it holds kMarker) or else the old one is put back as OUT; the rest is
// removed. Returns what it did, for a note ("" when nothing).
std::string recover_stale_outputs(const std::string& out);

// Whether `path` lies inside the folder `folder` (both resolved as plan_output_folder does).
bool is_inside(const std::string& path, const std::string& folder);

// Throws BadInput when `path` exists and is not a regular file (a symlink, FIFO, device,
// folder): what write_text and write_png call before they rename over it.
void check_replaceable_file(const std::string& path);

}  // namespace stinr
