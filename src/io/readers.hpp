#pragma once
// Per-format readers behind read_image (io/image_io.hpp).
#include <string>

#include "core/video.hpp"

namespace stinr::io {

Video read_png(const std::string& path);
Video read_tiff(const std::string& path);
// field: a motion field (H, W, 2), returned as 1 x 2 x H x W; otherwise the shapes read_image takes.
Video read_npy(const std::string& path, bool field = false);
// The same from a file's bytes already read (and checked: a shard's window arrays); `path` names it.
Video read_npy_bytes(const std::string& bytes, const std::string& path, bool field = false);
// A video file (.mkv, .avi, .mov, .nut, .mp4, ...) decoded by ffmpeg: its frames, full scale the
// pixel format's (a 12-bit grey video: 4095). Lossy codecs and YUV pixel formats are refused
// with the reason; BadInput without ffmpeg. The frame count, size and pixel format come from
// ffprobe first (no frame decoded), and what decoding needs is checked against 4 GiB of decoded
// frames and the memory there is before ffmpeg starts.
Video read_video_file(const std::string& path);
// Frames [first, first + count) of it (count 0: all), the others never held; `total` (when not
// null): the frames it holds.
Video read_video_file(const std::string& path, int first, int count, int* total);

// Refuses (BadInput) a header whose claim cannot be in the file, before anything that size is
// allocated: `claim_bytes` of raw data must fit in the `file_bytes` after the header when
// stored as is, or in at most 1100x the file when compressed (deflate expands at most ~1032:1).
// `what` says what was claimed ("TIFF header claims 4x3x1 samples").
void check_size_claim(const std::string& path, double claim_bytes, double file_bytes, bool compressed,
                      const std::string& what);

}  // namespace stinr::io
