#pragma once
// How a reconstruction is shown (PNG frames, videos): one scale for the whole video, from a
// percentile of its values (so one bright spot of a real capture does not leave the rest dark),
// then a display gamma. The data itself (recon.npy, the metrics) is never changed by this.
#include "core/video.hpp"

namespace stinr {

struct Display {
  double clip_percentile = 100;  // (0, 100]: this percentile of the values maps to full scale (100: the maximum)
  double gamma = 1;              // > 0: shown value = (scaled value clipped to [0, 1])^(1 / gamma) (2.2: the sRGB-like lift)
};

// 1 / the clip percentile of v's values (1 when it is not positive).
float display_scale(const Video& v, const Display& d);

// v on [0, 1] for writing at scale 1: negative values 0, values above the clip 1, then the gamma.
// scale (optional): the display_scale it used.
Video display_frames(const Video& v, const Display& d, float* scale = nullptr);

}  // namespace stinr
