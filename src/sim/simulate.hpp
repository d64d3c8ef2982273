#pragma once
// A simulated DiffuserCam video: ground truth -> forward model -> sensor. No I/O: the caller
// provides the truth and PSF (from files or the built-ins) and writes the result.
#include <string>

#include "backend/backend.hpp"
#include "core/json.hpp"
#include "core/video.hpp"
#include "sim/noise.hpp"

namespace stinr {

struct Simulation {
  Video truth;      // [0, 1]
  Video psf;        // sum 1 per channel
  Video clean;      // A x, noiseless
  SensorOutput sensor;
  Json manifest;    // everything needed to interpret the measurement
};

// truth: frames x channels x H x W in [0, 1]; psf: one frame, 1 or `truth` channels (a mono PSF
// serves every channel), H x W, sum 1 per channel. BadInput names any mismatch.
Simulation simulate(Backend& be, Video truth, Video psf, const SensorModel& sensor, uint64_t seed);

}  // namespace stinr
