// Kernel-check cases: The untrained network's layers: convolutions, activation, batch normalisation, upsampling.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_udn_cases(std::vector<KernelCase>& cases) {
  // The untrained network's convolutions (issue 13): 3x3 and 1x1, stride 1 and 2, odd and even
  // planes (stride 2 then reads the reflected row h), the smallest plane reflection allows, a
  // single channel each way, a layer of the udn's width, and planes whose weight gradient
  // takes several chunks (4 of 40 rows; rows of 5000, one a chunk).
  for (auto [cin, cout, h, w, k, s] : {std::array<uint32_t, 6>{3, 5, 7, 9, 3, 1}, {4, 6, 8, 8, 3, 2}, {5, 3, 9, 6, 3, 2},
                                       {8, 4, 5, 7, 1, 1}, {6, 2, 7, 5, 1, 2}, {2, 2, 2, 2, 3, 1}, {1, 1, 2, 3, 3, 2},
                                       {1, 1, 3, 3, 3, 1}, {16, 16, 32, 24, 3, 2}, {1, 2, 150, 100, 3, 1},
                                       {2, 1, 3, 5000, 1, 1}}) {
    const std::string v = std::to_string(cin) + " -> " + std::to_string(cout) + " channels, " + std::to_string(h) + "x" +
                          std::to_string(w) + ", " + std::to_string(k) + "x" + std::to_string(k) + ", stride " + std::to_string(s);
    const Conv2dParams p{cin, cout, h, w, k, s, 0};
    cases.push_back({"conv2d", v, Parity::Exact, 0, "", {{p.in_size(), Role::In, {}}, {p.weights(), Role::In, {}}, {p.out_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.conv2d(p, b[0], b[1], b[2]); }});
    cases.push_back({"conv2d_backward_data", v, Parity::Exact, 0, "",
                     {{p.out_size(), Role::In, {}}, {p.weights(), Role::In, {}}, {p.in_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.conv2d_backward_data(p, b[0], b[1], b[2]); }});
    for (uint32_t acc : {0u, 1u}) {
      Conv2dParams g = p;
      g.accumulate = acc;
      cases.push_back({"conv2d_backward_weights", v + (acc ? " accumulate" : ""), Parity::Exact, 0, "",
                       {{p.out_size(), Role::In, {}}, {p.in_size(), Role::In, {}}, {p.weights(), acc ? Role::InOut : Role::Out, {}}},
                       [g](Backend& be, const std::vector<View>& b) { be.conv2d_backward_weights(g, b[0], b[1], b[2]); }});
    }
  }
  // The untrained network's activation (slope 0.2, as the deep image prior) and upsampling: one
  // element, odd and even planes, a plane of one row or one pixel (every tap clamped).
  for (uint32_t n : {1u, 1000u, 100003u}) {
    const LeakyReluParams p{n, 0.2f};
    cases.push_back({"leaky_relu", "n=" + std::to_string(n), Parity::Exact, 0, "", {{n, Role::In, {}}, {n, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.leaky_relu(p, b[0], b[1]); }});
    cases.push_back({"leaky_relu_backward", "n=" + std::to_string(n), Parity::Exact, 0, "",
                     {{n, Role::In, {}}, {n, Role::In, {}}, {n, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.leaky_relu_backward(p, b[0], b[1], b[2]); }});
  }
  // Batch normalisation with one image's statistics: one value a channel (variance 0), odd
  // sizes, a channel of 100003 values and a layer of the udn's width; stats as the forward
  // pass leaves them (inv and gamma inv of either sign are fine for the arithmetic).
  for (auto [channels, n] : {std::array<uint32_t, 2>{1, 1}, {3, 63}, {5, 1000}, {2, 100003}, {128, 1024}}) {
    const BatchNormParams p{channels, n, 1e-5f};
    const std::string v = std::to_string(channels) + " channels of " + std::to_string(n);
    cases.push_back({"batch_norm", v, Parity::Exact, 0, "",
                     {{p.size(), Role::In, {}}, {2 * size_t(channels), Role::In, {}}, {p.size(), Role::Out, {}}, {3 * size_t(channels), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.batch_norm(p, b[0], b[1], b[2], b[3]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"batch_norm_backward", v, Parity::Exact, 0, "",
                     {{p.size(), Role::In, {}}, {3 * size_t(channels), Role::In, {}}, {2 * size_t(channels), Role::Out, {}}, {p.size(), Role::InOut, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.batch_norm_backward(p, b[0], b[1], b[2], b[3]); }});
  }
  for (auto [planes, h, w] : {std::array<uint32_t, 3>{1, 1, 1}, {2, 1, 5}, {3, 7, 9}, {4, 8, 8}, {16, 32, 24}}) {
    const UpsampleParams p{planes, h, w};
    const std::string v = std::to_string(planes) + " planes of " + std::to_string(h) + "x" + std::to_string(w);
    cases.push_back({"upsample2x", v, Parity::Exact, 0, "", {{p.in_size(), Role::In, {}}, {p.out_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.upsample2x(p, b[0], b[1]); }});
    cases.push_back({"upsample2x_backward", v, Parity::Exact, 0, "", {{p.out_size(), Role::In, {}}, {p.in_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.upsample2x_backward(p, b[0], b[1]); }});
  }
}

}  // namespace stinr::cases
