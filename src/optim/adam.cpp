#include "optim/adam.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace stinr {

Adam::Adam(Backend& be, size_t params, const AdamConfig& cfg) : be_(be), cfg_(cfg), n_(params) {
  m_ = be_.alloc(n_);  // zero-filled
  v_ = be_.alloc(n_);
}

AdamState Adam::state() const {
  AdamState s{std::vector<float>(n_), std::vector<float>(n_)};
  be_.download(*m_, s.m.data());
  be_.download(*v_, s.v.data());
  return s;
}

void Adam::restore(const AdamState& s) {
  if (s.m.size() != n_ || s.v.size() != n_)
    bad_input("Adam's saved state holds " + std::to_string(s.m.size()) + " and " + std::to_string(s.v.size()) +
              " moments, not " + std::to_string(n_));
  be_.upload(*m_, s.m.data());
  be_.upload(*v_, s.v.data());
}

void Adam::zero() { restore({std::vector<float>(n_, 0.f), std::vector<float>(n_, 0.f)}); }

void Adam::update(int k, const View& grad, const View& params, const std::vector<ParamGroup>& groups) {
  const float c1 = float(1.0 / (1.0 - std::pow(cfg_.b1, k))), c2 = float(1.0 / (1.0 - std::pow(cfg_.b2, k)));
  for (const ParamGroup& g : groups) {
    if (g.count == 0) continue;
    be_.adam({uint32_t(g.count), g.lr, float(cfg_.b1), float(cfg_.b2), cfg_.eps, c1, c2}, grad.sub(g.offset, g.count),
             params.sub(g.offset, g.count), View(*m_, g.offset, g.count), View(*v_, g.offset, g.count));
  }
}

double exponential_decay(double factor, int k, int iterations) {
  const double frac = iterations > 1 ? double(k - 1) / double(iterations - 1) : 0.0;
  return std::pow(factor, frac);
}

ParameterAverage::ParameterAverage(Backend& be, const View& params, float decay) : be_(be), decay_(decay) {
  values_ = be_.alloc(params.count);
  be_.axpby({uint32_t(params.count), 1.f, 0.f}, params, *values_);  // the average starts at the parameters
}

std::vector<float> ParameterAverage::state() const {
  std::vector<float> v(values_->size());
  be_.download(*values_, v.data());
  return v;
}

void ParameterAverage::restore(const std::vector<float>& s) {
  if (s.size() != values_->size())
    bad_input("the parameter average's saved state holds " + std::to_string(s.size()) + " values, not " +
              std::to_string(values_->size()));
  be_.upload(*values_, s.data());
}

void ParameterAverage::reset(const std::vector<float>& params) { restore(params); }

void ParameterAverage::update(int k, const View& params) {
  const float d = std::min(decay_, float(1 + k) / float(10 + k));
  be_.axpby({uint32_t(params.count), 1.f - d, d}, params, *values_);  // avg = d avg + (1 - d) p
}

}  // namespace stinr
