#pragma once
// Loading a PSF and its measurements together, prepared the same way and checked against
// each other, so every command that reconstructs starts from the same validated pair.
#include <string>

#include "core/preprocess.hpp"
#include "core/video.hpp"

namespace stinr {

struct PrepareOptions {
  Background bg;       // subtracted from the PSF and from every measurement frame
  int downsample = 1;  // box-downsampling factor of both (an integer)
  // The PSF's own factor (0: `downsample`). When the PSF is still an integer multiple k of the
  // measurements' size after it, it is box-downsampled by k more (DataPair::psf_resized).
  int psf_downsample = 0;
  Flip flip = Flip::None;  // of both (a camera mounted upside down)
  bool bgr = false;        // both files store blue, green, red: reversed to RGB
  std::string dark;        // a dark frame (a file) subtracted from every measurement frame first ("": none)
  Bayer bayer = Bayer::None;  // both files are raw Bayer mosaics of this pattern: demosaiced to RGB at half size
  int bit_depth = 0;          // the sensor's bits where the files store more (0: the file's own full scale)
  RawPacking packing = RawPacking::None;  // every file (PSF, measurements, dark frame) holds packed raw bytes
  int raw_width = 0;                       // their pixels per row (0: as many as the rows hold)
  // Only frames [first_frame, first_frame + frame_count) of the measurements (frame_count 0: all):
  // a shard's. Every step above is frame by frame, so they are those frames of the whole.
  int first_frame = 0, frame_count = 0;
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
  long psf_saturated = 0;  // clipped PSF values (clipped_values, as read)
  int psf_resized = 1;     // the extra factor the PSF was downsampled by to match the measurements
  int psf_frames = 1;      // images in the PSF file (a stack is averaged, pixel by pixel)
  int meas_frames = 0;     // frames the measurements hold (all of them, when only some were read)
  std::string bayer_from_file;  // the Bayer pattern the files stated (a DNG's CFA) when none was given
};

// Values a sensor clipped in one image: those at the file's full scale, or, when at least
// kClipPlateau values share the image's maximum, those (a capture's clipped plateau below the
// file's full scale: the DiffuserCam tutorial's 12-bit PSF has 192 values at 65520). A
// measurement's weights use the file's full scale only: at a few photons per pixel many values
// share the maximum without being clipped.
constexpr long kClipPlateau = 8;
long clipped_values(const Video& image);

// The pixel-by-pixel mean of a video's frames (a PSF captured as a stack), one frame.
Video average_frames(const Video& v);

// Reads the PSF (one image, or a stack whose mean it takes) and the measurements (a file or a
// folder of frames), prepares both and checks them: both must have the same height and width
// after downsampling (or the PSF an integer multiple of it), and the PSF must have one channel
// or as many as the measurements (a mono PSF is used for every channel). Errors name the file
// and the mismatch. A raw mosaic is demosaiced by the pattern given or, without one, by the one
// its files state (DNG). Order: packed raw unpacked, dark frame, Bayer demosaic, background, channel order, flip,
// downsampling; the saturation mask goes through the same steps.
DataPair load_pair(const std::string& psf_path, const std::string& meas_path, const PrepareOptions& opt);

// The preparation applied to a PSF alone (background, channel order, flip, downsampling by
// psf_downsample or downsample; sum 1 per channel).
Video prepare_psf(Video psf, const std::string& path, const PrepareOptions& opt);

}  // namespace stinr
