#pragma once
// What the gradient checks share (gradient_check.cpp, gradient_check_udn.cpp): the difference
// quotient they compare with, and the untrained network's layer checks.
#include <functional>
#include <string>
#include <vector>

#include "check/gradient_check.hpp"

namespace stinr::gradcheck {

double dot(const std::vector<float>& a, const std::vector<float>& b);
// Compares `grad` with a fourth-order central difference of loss(v) over the coordinates
// `coords` of v (loss evaluated with v[i] replaced), step h.
GradientResult compare(const std::vector<float>& v, const std::vector<float>& grad, const std::vector<size_t>& coords,
                       double h, const std::function<double(const std::vector<float>&)>& loss);
std::vector<size_t> every(size_t n, size_t step);  // 0, step, 2 step, ... below n

std::vector<GradientResult> check_conv2d(Backend& be, const Conv2dParams& p, uint64_t seed);
std::vector<GradientResult> check_batch_norm(Backend& be, const BatchNormParams& p, uint64_t seed);
GradientResult check_layer(Backend& be, const std::string& op, const std::string& variant, size_t n, size_t m,
                           const std::function<void(const View& x, const View& y)>& f,
                           const std::function<void(const View& x, const View& g, const View& dx)>& df, uint64_t seed);

}  // namespace stinr::gradcheck
