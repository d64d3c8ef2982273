#pragma once
// The scene benchmark's cases (`stinr bench scenes`, docs/quality.md): every procedural class
// (sim/procedural.hpp) at every photon level through every PSF, each case's size, length,
// channels and scene drawn from its own seed. Two splits with disjoint seeds, fixed before any
// result was looked at: "tune", on which every default is chosen, and "test", reported as it
// falls. No I/O.
#include <cstdint>
#include <string>
#include <vector>

namespace stinr::quality {

// The PSFs: "microlens" (the simulator's random microlens PSF at the case's size, seeded) and
// "real8", "real16": the real DiffuserCam PSF of ../shared box-downsampled by 8 (150 x 200) or
// 16 (75 x 100), its centre cropped to the case's size (a smaller sensor behind the same
// diffuser: two scales of the same caustic).
const std::vector<std::string>& bench_psfs();
// The downsampling of a real PSF kind (8, 16), 0 for the microlens PSF; BadInput for another name.
int real_psf_factor(const std::string& psf);
// The photon levels: photons at the brightest noiseless sensor pixel of a frame.
const std::vector<double>& bench_photons();
const std::vector<std::string>& bench_splits();  // tune, test

struct BenchCase {
  std::string id;     // split-class-pPHOTONS-PSF-seed, e.g. "test-thin-p10-real16-2031"
  std::string split, klass, psf;
  double photons = 0;
  int frames = 12, channels = 1, height = 72, width = 96;
  uint64_t seed = 0;  // the scene's, the microlens PSF's and (seed + 1) the noise's
  // The sizes the benchmark draws from (never only square; within the PSF's size): a third of
  // the cases are 72 x 96 with 12 frames, the size the time target is measured at.
  bool standard() const { return height == 72 && width == 96 && frames == 12; }
};

// Every case of a split: classes x photons x PSFs, in that order. BadInput for another split.
std::vector<BenchCase> bench_cases(const std::string& split);

// A selection of a split's cases; an empty list selects every value. standard_only keeps the
// 72 x 96 x 12-frame cases (the time target's size).
struct CaseFilter {
  std::vector<std::string> classes, psfs;
  std::vector<double> photons;
  bool standard_only = false;
};
// The split's cases the filter keeps, in bench_cases' order. BadInput naming the value for an
// unknown class, PSF kind or photon level, or when no case is left.
std::vector<BenchCase> select_cases(const std::string& split, const CaseFilter& filter);

}  // namespace stinr::quality
