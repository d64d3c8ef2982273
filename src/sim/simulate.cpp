#include "sim/simulate.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr {

Simulation simulate(Backend& be, Video truth, Video psf, const SensorModel& sensor, uint64_t seed) {
  const Shape& t = truth.shape;
  const Shape& p = psf.shape;
  if (p.height != t.height || p.width != t.width)
    bad_input("the PSF is " + std::to_string(p.height) + "x" + std::to_string(p.width) + " but the scene is " +
              std::to_string(t.height) + "x" + std::to_string(t.width) + ": they must be the same size");
  if (p.channels != t.channels) {
    if (p.channels != 1)
      bad_input("the PSF has " + std::to_string(p.channels) + " channels but the scene has " + std::to_string(t.channels));
    Video wide(Shape{1, t.channels, p.height, p.width});
    for (int c = 0; c < t.channels; ++c) std::copy(psf.plane(0, 0), psf.plane(0, 0) + p.plane(), wide.plane(0, c));
    psf = std::move(wide);
  }
  Simulation s;
  DiffuserModel A(be, psf, t.frames);
  auto x = be.alloc(truth.data.size()), y = be.alloc(truth.data.size());
  be.upload(*x, truth.data.data());
  A.apply(*x, *y);
  s.clean = Video(t);
  be.download(*y, s.clean.data.data());
  // The forward model of a non-negative scene with a non-negative PSF is non-negative up to
  // FFT rounding (~1e-7 of the maximum); clamp that away before photon sampling.
  for (float& v : s.clean.data) v = std::max(v, 0.f);
  s.sensor = simulate_sensor(s.clean, sensor, seed);
  float clean_max = 0, dn_max = 0;
  for (float v : s.clean.data) clean_max = std::max(clean_max, v);
  for (float v : s.sensor.counts.data) dn_max = std::max(dn_max, v);
  Json m = Json::object();
  m.set("frames", t.frames).set("channels", t.channels).set("height", t.height).set("width", t.width);
  m.set("photons", sensor.photons).set("read_noise", sensor.read_noise).set("bits", sensor.bits);
  long saturated = 0;
  for (float v : s.sensor.counts.data) saturated += v >= s.sensor.counts.full_scale;
  m.set("full_well", sensor.full_well).set("saturated_values", double(saturated));
  m.set("noise_seed", double(seed));
  m.set("noiseless_max", clean_max);
  m.set("photon_scale", s.sensor.photon_scale);  // photons per unit of the noiseless measurement
  m.set("dn_per_photon", s.sensor.dn_per_photon);  // stored value per photon in meas/*.png
  m.set("measurement_max_dn", dn_max);
  m.set("fft_grid", std::to_string(A.fft_shape().ny) + "x" + std::to_string(A.fft_shape().nx));
  m.set("backend", be.kind_name()).set("device", be.device_name());
  s.manifest = m;
  s.truth = std::move(truth);
  s.psf = std::move(psf);
  return s;
}

}  // namespace stinr
