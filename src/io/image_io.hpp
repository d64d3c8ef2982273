#pragma once
// Reading PSFs and measurements, writing pictures. Values are returned as stored (an 8-bit
// PNG gives 0..255, a 16-bit TIFF 0..65535, float TIFF/.npy as is); scaling is the caller's
// choice (core/preprocess.hpp). Every reader rejects with Error(BadInput) naming the file and
// what is wrong: missing, unreadable, corrupt, unsupported depth or layout, NaN/Inf.
#include <functional>
#include <cstdint>
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr {

// One file: .png (8/16-bit grey, grey+alpha, RGB, RGBA; alpha dropped), .tif/.tiff (8/16-bit
// unsigned or 32-bit float, 1, 3 or 4 samples, strips), .npy (float32, float64, uint16,
// uint8; shape (H,W), (H,W,C), (N,H,W) or (N,H,W,C), C in {1,3}). A 4-D or 3-D (N,H,W)
// .npy is a video; everything else is one frame.
Video read_image(const std::string& path);

// A file (as read_image) or a folder of frames sorted by name, each a single frame of the same
// shape. Files in the folder with other extensions are ignored; none at all is an error. If
// any file is named frame_*, only those are frames (stinr's output folders also hold pictures
// such as trajectories.png).
Video read_frames(const std::string& path);
// Frames [first, first + count) of it (count 0: all), reading only those files of a folder (a
// single file is read whole and cut); `total` (when not null): the frames it holds. BadInput
// naming the path when the range is past them.
Video read_frames(const std::string& path, int first, int count, int* total);

// Writes every frame as dir/frame_000.png, frame_001.png, ... (more digits when there are more
// than 1000 frames, so names still sort), creating dir. bits and scale as write_png.
void write_frames(const std::string& dir, const Video& v, int bits, float scale);

// Writes `text` to path through a temporary file, so a reader never sees half of it. An
// existing path must be a regular file (check_replaceable_file, io/safe_output.hpp).
void write_text(const std::string& path, const std::string& text);

// Every file stinr reads is checked first, without opening it (so that a FIFO never blocks):
// BadInput naming `path` unless it is a regular file (a symlink to one is fine) of at most
// max_bytes; a folder, FIFO, device, socket, dangling link or link loop is named as such.
// Returns its size.
inline constexpr uint64_t kMaxInputBytes = uint64_t(16) << 30;  // 16 GiB: a long raw video in one file
uint64_t check_input_file(const std::string& path, uint64_t max_bytes = kMaxInputBytes);

// The whole file as text; BadInput naming the path when it cannot be read or is over max_bytes.
std::string read_text(const std::string& path, size_t max_bytes = size_t(64) << 20);

// Integer pictures onto [0, 1] (value / full_scale); float data unchanged.
Video to_unit(Video v);

// Whether `path` names a video file by its extension (.mkv .avi .mov .nut .mp4 ...).
bool is_video_file(const std::string& path);

// Files read_frames would take from a folder, sorted by name.
std::vector<std::string> list_frames(const std::string& dir);
// The order list_frames sorts names in: digit runs by value (f2 before f10), else as strings.
bool natural_less(const std::string& a, const std::string& b);

// Writes one frame of `v` as PNG, bits 8 or 16, value -> round(clamp(value * scale, 0, 1) *
// (2^bits - 1)); NaN is written as 0. Written to a temporary file and renamed, so a failed
// write leaves nothing behind. Grey for 1 channel, RGB for 3. A non-empty `software` is written
// as the PNG's Software text: what made it (file_made_by, io/safe_output.hpp, reads it back).
void write_png(const std::string& path, const Video& v, int frame, int bits, float scale,
               const std::string& software = "");

// One frame of `v` as a float32 .npy of shape (H, W) for one channel, (H, W, C) otherwise,
// through a temporary file as write_text.
void write_npy(const std::string& path, const Video& v, int frame);
// The whole video as a float32 .npy of shape (F, H, W, C), C >= 1 (a motion field: C = 2, dx then dy).
void write_npy_video(const std::string& path, const Video& v);

// Motion fields (inr/motion_field.hpp) as files: dir/motion_000.npy, ... one (H, W, 2) float32
// per frame. read_motion gives frames x 2 x H x W from those files, or from dir/motion.npy
// (F, H, W, 2) when there are none, or an empty Video when dir holds neither; a file of another
// shape is refused, naming it.
void write_motion(const std::string& dir, const Video& field);
Video read_motion(const std::string& dir);

}  // namespace stinr
