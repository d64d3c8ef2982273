#pragma once
// Loading a PSF and its measurements together, prepared the same way and checked against
// each other, so every command that reconstructs starts from the same validated pair.
#include <string>

#include "core/preprocess.hpp"
#include "core/video.hpp"

namespace stinr {

struct PrepareOptions {
  Background bg;       // subtracted from the PSF and from every measurement frame
  int downsample = 1;  // box-downsampling factor of both (a power of two)
};

struct DataPair {
  Video psf;   // 1 frame, channels 1 or 3, normalised to sum 1 per channel
  Video meas;  // N frames, as stored (after background and downsampling)
  // Saturation: values stored at the file's full scale (65535 in a 16-bit file, 255 in an 8-bit
  // one) were clipped by the sensor and say only "at least this much". weights is 0 for every
  // measurement value that holds such a pixel (after downsampling, a box with any) and 1
  // elsewhere; empty when nothing is saturated or the file is float (no known full scale).
  Video weights;
  long saturated = 0;  // values with weight 0
};

// Reads the PSF (one image) and the measurements (a file or a folder of frames), prepares both
// and checks them: the PSF must be a single frame, both must have the same height and width
// after downsampling, and the PSF must have one channel or as many as the measurements (a
// mono PSF is used for every channel). Errors name the file and the mismatch.
DataPair load_pair(const std::string& psf_path, const std::string& meas_path, const PrepareOptions& opt);

// The preparation applied to a PSF alone (background, downsampling, sum-1 per channel).
Video prepare_psf(Video psf, const std::string& path, const PrepareOptions& opt);

}  // namespace stinr
