#include "plan/plan.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {
namespace {

constexpr double kChi2Median = 0.454936;  // median of chi-square with 1 degree of freedom

double median(std::vector<double>& v) {
  if (v.empty()) return 0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(m), v.end());
  return v[m];
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

int pow2_floor(double v) {
  int p = 1;
  while (double(p) * 2 <= v) p *= 2;
  return p;
}

}  // namespace

namespace {

// Ratio-of-sums accumulators (unbiased at low counts): squared detail against the mean.
struct Sums {
  double detail = 0, mean = 0;
};

// Spatial: the Haar diagonal detail of each 2x2 block brighter than `floor`.
double spatial_gain(const Video& meas, double floor, Sums& sums) {
  const Shape& s = meas.shape;
  std::vector<double> r;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c) {
      const float* p = meas.plane(f, c);
      for (int y = 0; y + 1 < s.height; y += 2)
        for (int x = 0; x + 1 < s.width; x += 2) {
          const double a = p[size_t(y) * s.width + x], b = p[size_t(y) * s.width + x + 1];
          const double cc = p[size_t(y + 1) * s.width + x], d = p[size_t(y + 1) * s.width + x + 1];
          const double m = (a + b + cc + d) / 4, hh = (a - b - cc + d) / 2;
          if (m > floor) r.push_back(hh * hh / m), sums.detail += hh * hh, sums.mean += m;
        }
    }
  return median(r) / kChi2Median;
}

// Temporal: consecutive frame differences of values brighter than `floor`.
double temporal_gain(const Video& meas, double floor, Sums& sums) {
  const Shape& s = meas.shape;
  std::vector<double> r;
  const size_t n = size_t(s.channels) * s.plane();
  for (int f = 0; f + 1 < s.frames; ++f) {
    const float* p = meas.plane(f, 0);
    const float* q = meas.plane(f + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      const double m = 0.5 * (double(p[i]) + q[i]), d = double(q[i]) - p[i];
      if (m > floor) r.push_back(d * d / (2 * m)), sums.detail += d * d, sums.mean += 2 * m;
    }
  }
  return median(r) / kChi2Median;
}

// Motion: the mean of the first third of the frames (k of them) against that of the last third
// (slow motion adds up while the noise averages down), against what the noise alone gives, from
// the spread of the frames inside each third: no noise model needed, and motion inside a third
// only raises the reference (a conservative test).
double thirds_ratio(const Video& meas, int k, double gain) {
  const Shape& s = meas.shape;
  const size_t n = size_t(s.channels) * s.plane();
  double diff_energy = 0, noise_energy = 0;
  for (size_t i = 0; i < n; ++i) {
    double a = 0, b = 0;
    for (int f = 0; f < k; ++f) a += meas.plane(f, 0)[i];
    for (int f = s.frames - k; f < s.frames; ++f) b += meas.plane(f, 0)[i];
    a /= k, b /= k;
    diff_energy += (a - b) * (a - b);
    if (k > 1) {
      double va = 0, vb = 0;
      for (int f = 0; f < k; ++f) va += std::pow(meas.plane(f, 0)[i] - a, 2);
      for (int f = s.frames - k; f < s.frames; ++f) vb += std::pow(meas.plane(f, 0)[i] - b, 2);
      noise_energy += (va + vb) / (k - 1) / k;
    } else {  // one frame per third: the noise model's 2 g mean
      noise_energy += gain * std::max(0.5 * (a + b), 0.0) * 2.0;
    }
  }
  return noise_energy > 0 ? diff_energy / noise_energy : 0;
}

// The ratios' spread under no motion. Values count by their noise variance (the mean, for
// Poisson counts): M_eff = (sum m)^2 / sum m^2. Thirds: the difference of two means of k frames
// (relative variance 2 / M_eff) over the within-third variance (2 (k - 1) degrees of freedom a
// value; the noise model's when k = 1). Pair: F - 1 consecutive differences, each sharing a
// frame with the next (relative variance 3 / ((F - 1) M_eff)), over the Haar estimate from F
// frames of M / 4 blocks (8 / (F M_eff)).
void z_scores(const std::vector<double>& mean, int frames, int k, NoiseStats& st) {
  double msum = 0, m2sum = 0;
  for (double m : mean) msum += std::max(m, 0.0), m2sum += std::max(m, 0.0) * std::max(m, 0.0);
  const double meff = m2sum > 0 ? msum * msum / m2sum : 0;
  if (!(meff > 0)) return;
  const double sd_thirds = std::sqrt(2.0 / meff + (k > 1 ? 1.0 / ((k - 1) * meff) : 0.0));
  const double sd_pair = std::sqrt(3.0 / ((frames - 1) * meff) + 8.0 / (frames * meff));
  st.motion_z = (st.motion_ratio - 1) / sd_thirds;
  st.pair_z = st.pair_ratio > 0 ? (st.pair_ratio - 1) / sd_pair : 0;
}

// The brightest pixel of a frame: the median over frames of each frame's 99.9th percentile of
// 2x2 block means (the temporal mean would dim what moves; blocks halve the noise).
double frame_peak(const Video& meas) {
  const Shape& s = meas.shape;
  std::vector<double> peaks;
  for (int f = 0; f < s.frames; ++f) {
    std::vector<double> blocks;
    for (int c = 0; c < s.channels; ++c) {
      const float* q = meas.plane(f, c);
      for (int y = 0; y + 1 < s.height; y += 2)
        for (int x = 0; x + 1 < s.width; x += 2)
          blocks.push_back(0.25 * (double(q[size_t(y) * s.width + x]) + q[size_t(y) * s.width + x + 1] +
                                   q[size_t(y + 1) * s.width + x] + q[size_t(y + 1) * s.width + x + 1]));
    }
    peaks.push_back(percentile(std::move(blocks), 0.999));
  }
  return median(peaks);
}

}  // namespace

float fista_tv_rule(double photons) {
  return float(std::clamp(kTvScale * std::pow(std::max(photons, 1e-3), -kTvPower), 1e-6, 1e-1));
}

SpaceTimeWeights fista_st_rule(const NoiseStats& noise, int frames) {
  SpaceTimeWeights w;
  const bool moving = frames > 1 && (noise.motion_z > kMotionZ || noise.pair_z > kMotionZ);
  w.tv_time = float(!moving ? kStMuStill : noise.photons >= kFramePhotons ? kStMuBright : kStMuMoving);
  w.tv = moving ? float(kStTvFactor * fista_tv_rule(noise.photons)) : fista_tv_rule(noise.photons * std::max(1, frames));
  return w;
}

float wiener_lambda_rule(double photons) {
  return float(std::clamp(kWienerScale * std::pow(std::max(photons, 1e-3), -kWienerPower), 1e-4, 1e4));
}

NoiseStats measure_noise(const Video& meas) {
  const Shape& s = meas.shape;
  NoiseStats st;
  // The temporal mean, and the brightness below which blocks are left out (dark blocks carry
  // little signal and few photons: their ratio is dominated by quantisation and background).
  std::vector<double> mean(size_t(s.channels) * s.plane(), 0.0);
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += meas.plane(f, 0)[i] / double(s.frames);
  const double peak = percentile(mean, 0.999);
  if (!(peak > 0)) bad_input("the measurements are zero or negative everywhere: no noise level to estimate");
  const double floor = 0.05 * peak;
  Sums spatial;
  st.gain_spatial = spatial_gain(meas, floor, spatial);
  if (s.frames > 1) {
    Sums temporal;
    st.gain_temporal = temporal_gain(meas, floor, temporal);
    // Frame-to-frame change against the spatial noise estimate, both as ratios of sums: 1 for
    // noise alone, more when consecutive frames differ (fast or oscillating motion, which the
    // thirds average away).
    if (spatial.detail > 0 && spatial.mean > 0 && temporal.mean > 0)
      st.pair_ratio = (temporal.detail / temporal.mean) / (spatial.detail / spatial.mean);
    st.gain = st.gain_spatial > 0 ? std::min(st.gain_spatial, st.gain_temporal) : st.gain_temporal;
    const int k = std::max(1, s.frames / 3);
    st.motion_ratio = thirds_ratio(meas, k, st.gain);
    z_scores(mean, s.frames, k, st);
  } else {
    st.gain = st.gain_spatial;
  }
  st.photons = st.gain > 0 ? frame_peak(meas) / st.gain : 0;
  return st;
}

namespace {

std::string motion_reason(const NoiseStats& n, bool moving) {
  return "motion: the first third of the frames differs from the last third " + num(n.motion_ratio, 3) +
         " times as much as their noise alone would make it (" + num(n.motion_z, 2) +
         " standard deviations from noise alone), consecutive frames " + num(n.pair_ratio, 3) + " times (" + num(n.pair_z, 2) +
         "); more than " + num(kMotionZ, 2) + " standard deviations is motion: " +
         (moving ? "moving" : "still, one object from every frame");
}

// The INR's model for these frames: encoding, Object MLP and window; its lines into `lines`.
void plan_model(const Shape& s, double per_object, Plan& p, std::vector<std::string>& lines) {
  // The encoding's highest frequency: finer detail only where the photons resolve it, and never
  // above a quarter of the smaller side (4 pixels per cycle).
  const int side_cap = pow2_floor(std::min(s.height, s.width) / 4.0);
  const int by_noise = per_object < 500 ? 4 : per_object < 5000 ? 8 : 16;
  p.enc_max_freq = std::max(1, std::min(by_noise, side_cap));
  if (p.motion) lines.push_back("a Motion MLP of 2 x 32");
  lines.push_back("encoding up to " + std::to_string(p.enc_max_freq) + " cycles across the image (" +
                  std::to_string(by_noise) + " for " + num(per_object, 3) + " photons per object" +
                  (side_cap < by_noise ? ", capped at a quarter of the smaller side, " + std::to_string(side_cap) : "") + ")");
  p.object_depth = 4;
  p.object_width = p.enc_max_freq >= 16 ? 128 : 64;
  lines.push_back("Object MLP " + std::to_string(p.object_depth) + " x " + std::to_string(p.object_width) +
                  (p.object_width > 64 ? " (fine detail to represent)" : " (what the noise resolves)"));
  p.window = std::min(s.frames, 25);
  lines.push_back(std::to_string(p.window) + " frame(s) reconstructed together" +
                  (s.frames > 25 ? " (windows of 25, the paper's longest)" : " (all of them)"));
  p.overlap = plan_overlap(s.frames, p.window, p.motion);
  if (p.overlap > 0)
    lines.push_back("consecutive windows share " + std::to_string(p.overlap) + " frames, blended across so the video does not jump "
                    "where one window gives way to the next (" +
                    (p.motion ? "a fifth of a window, for windows with their own object and motion" : "2 frames: a still object per window") +
                    ")");
}

float tv_rule(double scale, double power, double photons) {
  return float(std::clamp(scale * std::pow(std::max(photons, 1e-3), -power), 1e-6, 1e-1));
}
float tv_for(double photons) { return fista_tv_rule(photons); }
float tv_inr(double photons) { return tv_rule(kInrTvScale, kInrTvPower, photons); }

// The solver, by what measured best on the scene benchmark's tuning split (docs/baselines.md,
// "Space-time TV: the plan"; a default changes only where a gain was measured there). Without
// motion, space-time TV with a temporal weight that holds a window close to one image: level
// with averaging on still scenes, ahead of it where thin motion goes unseen. Moving and bright:
// frame by frame (space-time TV's gain there was measured only at weights chosen on the
// truth). Moving and dim: the INR, level with space-time TV there on the tuning split's mean.
void plan_solver(const Shape& s, double per_object, Plan& p) {
  const NoiseStats& n = p.noise;
  p.st = fista_st_rule(n, s.frames);
  if (!p.motion) {
    p.solver = "fista-st";
    p.tv = tv_for(per_object);  // averaging's weight: what the time-constant limit takes
    p.reasons.push_back("solver: space-time TV over each window of " + std::to_string(p.window) + " frames (fista-st), mu_t " +
                        num(p.st.tv_time, 3) + " (a change over a frame costs what one over " + num(p.st.tv_time, 3) +
                        " pixels does: close to one image from every frame, the answer for a static scene, yet free to follow "
                        "motion too faint to measure) and weight " + num(p.st.tv, 3) + " for the " + num(per_object, 3) +
                        " photons of every frame together");
  } else if (n.photons >= kFramePhotons) {
    p.solver = "fista";
    p.tv = tv_for(n.photons);
    p.reasons.push_back("solver: frame by frame (FISTA-TV, weight " + num(p.tv, 3) + "): " + num(n.photons, 3) +
                        " photons per frame (at least " + num(kFramePhotons, 3) + ") resolve each frame alone");
  } else {
    p.solver = "inr";
    p.tv = tv_inr(n.photons);
    p.reasons.push_back("solver: the space-time INR: moving, and " + num(n.photons, 3) + " photons per frame (below " +
                        num(kFramePhotons, 3) + ") are too few for each frame alone");
    check_inr_fits(s);
  }
}

// The INR's schedule: warm start, steps, validation and the motion prior.
std::string plan_schedule(int frames, Plan& p) {
  const double photons = p.noise.photons;
  p.frames_per_step = std::min(2, frames);
  p.max_steps = 3000;
  p.warm_start_steps = kWarmStartSteps;
  p.warm_start_tv = tv_inr(photons);
  p.tv_frame = tv_inr(photons);
  p.holdout = kHoldout;
  p.motion_prior = kMotionPrior;
  // Moving: space-time TV's frames of each window, ahead of FISTA-TV's as the start on the
  // tuning split (docs/space_time.md, "The INR's warm start"); still (an INR asked for with
  // --motion): FISTA-TV's, as measured before.
  p.warm_start_solver = p.motion ? "fista-st" : "fista";
  const std::string target = p.motion ? "space-time TV's frames of each window (the rule's tv " + num(p.st.tv, 3) + ", mu_t " +
                                        num(p.st.tv_time, 3) + ")"
                                      : "FISTA-TV's frames (weight " + num(tv_inr(photons), 3) + ")";
  return std::to_string(p.warm_start_steps) + " steps fitted to " + target + ", then up to " + std::to_string(p.max_steps) + " on the measurements with the learning rates decaying to a tenth; " +
         num(100 * p.holdout, 3) +
         "% of the values held out: the parameters where their loss was lowest are kept, and it stops when "
         "that loss has not fallen for a quarter of the steps" +
         (p.motion ? "; the motion held at rest where the data do not move it (a prior of " +
                         num(1.0 / std::sqrt(double(kMotionPrior)), 3) + " px)"
                   : std::string());
}

}  // namespace

void check_inr_fits(const Shape& s) {
  const size_t pixels = size_t(s.height) * size_t(s.width);
  if (pixels > kInrMaxPixels) {
    int f = 2;
    while (pixels / (size_t(f) * f) > kInrMaxPixels) f *= 2;
    bad_input("the INR takes frames of at most " + std::to_string(kInrMaxPixels) + " pixels; these are " +
              std::to_string(s.height) + "x" + std::to_string(s.width) + ": --downsample " + std::to_string(f) + " fits");
  }
  if (s.height < kInrMinSide || s.width < kInrMinSide)
    bad_input("the INR needs frames of at least " + std::to_string(kInrMinSide) + "x" + std::to_string(kInrMinSide) +
              " pixels; these are " + std::to_string(s.height) + "x" + std::to_string(s.width));
}

Plan make_plan(const Video& meas, long saturated) {
  const Shape& s = meas.shape;
  // What the plan measures from needs frames (its noise estimate compares neighbouring pixels)
  // and a count of saturated values the video can hold: refused here, for every caller.
  if (s.frames < 1 || s.height < kPlanMinSide || s.width < kPlanMinSide)
    bad_input("the plan measures the noise and motion of frames of at least " + std::to_string(kPlanMinSide) + "x" +
              std::to_string(kPlanMinSide) + " pixels; these are " + std::to_string(s.height) + "x" + std::to_string(s.width) +
              " (" + std::to_string(s.frames) + " frame(s)): give a method and its weights instead (--method fista --tv W)");
  if (saturated < 0 || double(saturated) > double(meas.data.size()))
    bad_input("saturated " + std::to_string(saturated) + ": must be a count of the measurements' values, 0 to " +
              std::to_string(meas.data.size()));
  Plan p;
  p.noise = measure_noise(meas);
  const NoiseStats& n = p.noise;
  p.channels = s.channels;
  p.reasons.push_back(std::string(s.channels == 3 ? "RGB" : "mono") + " measurements: " + std::to_string(s.channels) +
                      " output channel(s)");
  // Motion: only where the frames differ by more than their noise.
  if (s.frames < 2) {
    p.motion = false;
    p.reasons.push_back("one frame: no motion to model");
  } else {
    p.motion = n.motion_z > kMotionZ || n.pair_z > kMotionZ;  // slow or fast
    p.reasons.push_back(motion_reason(n, p.motion));
  }
  // Noise: photons per frame, and per object when the frames are fitted together.
  const double per_object = n.photons * s.frames;
  p.reasons.push_back("light: about " + num(n.photons, 3) + " photons at the brightest pixel of a frame (a pixel at the "
                      "working resolution, after any downsampling; one photon reads as " + num(n.gain, 3) +
                      " in the measurements' units, estimated from their noise), " + num(per_object, 3) + " over the " +
                      std::to_string(s.frames) + " frames");
  // The INR's sizes and schedule (kept in the plan for --motion on or off, which runs the INR),
  // said after the solver only where the INR is what runs: the plan says what will run.
  std::vector<std::string> inr_lines;
  plan_model(s, per_object, p, inr_lines);
  plan_solver(s, per_object, p);
  inr_lines.push_back(plan_schedule(s.frames, p));
  for (const std::string& l : inr_lines) p.inr_reasons.push_back("the INR: " + l);
  if (p.solver == "inr") p.reasons.insert(p.reasons.end(), p.inr_reasons.begin(), p.inr_reasons.end());
  p.saturated = saturated;
  if (saturated > 0)
    p.reasons.push_back(std::to_string(saturated) + " measurement value(s) (" + num(100.0 * double(saturated) / double(meas.data.size()), 3) +
                        "%) saturated at the file's full scale: left out of the loss (FISTA, INR)");
  return p;
}

int grid_finest(const Plan& p) { return kGridCellsPerCycle * p.enc_max_freq; }

InrConfig plan_config(const Plan& p) {
  InrConfig c = inr_preset("small");
  c.motion = p.motion;
  c.motion_depth = p.motion_depth, c.motion_width = p.motion_width;
  c.object_depth = p.object_depth, c.object_width = p.object_width;
  c.enc_levels = int(std::lround(std::log2(double(p.enc_max_freq)))) + 1;
  c.frames_per_step = p.frames_per_step;
  c.iterations = p.max_steps;
  c.tv = p.inr_tv;
  return c;
}

int plan_overlap(int frames, int window, bool motion) {
  if (window <= 0 || window >= frames) return 0;
  const int k = motion ? std::max(2, int(std::lround(window * kOverlapFraction))) : std::min(2, window / 2);
  return std::min(k, window / 2);
}


}  // namespace stinr
