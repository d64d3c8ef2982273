// Kernel-check cases: The MLPs (per layer and fused, fp32 and fp16), the output activation and Adam.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_mlp_cases(std::vector<KernelCase>& cases) {
  // MLP layers at the paper's shapes (Object MLP: encoding -> 256, 256 -> 256, 256 -> C; Motion
  // MLP: 2 + encoded t -> 64, 64 -> 2), a 1x1x1 layer, and strided rows (the output then
  // keeps the caller's values between rows: InOut). Then fp16 storage (--precision fp16): the
  // Object MLP's first (fp32 encoding in), hidden and last (fp32 z out) layers, a strided layer
  // and the smallest, their half tensors filled with halves.
  constexpr uint32_t kAll = kHalfIn | kHalfWeights | kHalfOut;
  for (auto [n, in, out, relu, pad, h] :
       {std::array<uint32_t, 6>{1, 1, 1, 1, 0, 0}, {1000, 34, 256, 1, 0, 0}, {777, 256, 256, 1, 0, 0}, {300, 256, 3, 0, 0, 0},
        {513, 15, 64, 1, 3, 0}, {129, 64, 2, 0, 5, 0}, {1, 2, 2, 1, 0, kAll}, {1000, 34, 256, 1, 0, kHalfWeights | kHalfOut},
        {777, 256, 256, 1, 0, kAll}, {300, 256, 3, 0, 0, kHalfIn | kHalfWeights}, {513, 16, 64, 1, 2, kAll}}) {
    const MlpParams p{n, in, out, in + pad, out + pad, relu, h};
    const bool hi = h & kHalfIn, hw = h & kHalfWeights, ho = h & kHalfOut;
    const size_t ni = size_t(n - 1) * p.in_stride + in, no = size_t(n - 1) * p.out_stride + out;
    auto slots = [](size_t e, bool half) { return half ? half_slots(e) : e; };
    auto fill = [](bool half, float a) { return half ? BufSpec::Fill(halves(-a, a)) : BufSpec::Fill(); };
    const std::string v = std::to_string(n) + " x " + std::to_string(in) + " -> " + std::to_string(out) + (relu ? " relu" : "") +
                          (pad ? " strided" : "") +
                          (h ? std::string(" fp16") + (hi ? " in" : "") + " weights" + (ho ? " out" : "") : "");
    const Role out_role = pad ? Role::InOut : Role::Out;
    cases.push_back({"mlp_forward", v, Parity::Exact, 0, "",
                     {{slots(ni, hi), Role::In, fill(hi, 1.f)}, {slots(p.weights(), hw), Role::In, fill(hw, 0.5f)},
                      {slots(no, ho), out_role, fill(ho, 1.f)}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_forward(p, b[0], b[1], b[2]); }});
    MlpParams d = p;
    d.half = h & (kHalfIn | kHalfWeights);  // its output is a gradient: fp32
    cases.push_back({"mlp_backward_data", v, Parity::Exact, 0, "",
                     {{no, Role::In, {}}, {slots(p.weights(), hw), Role::In, fill(hw, 0.5f)}, {slots(ni, hi), Role::In, fill(hi, 1.f)},
                      {ni, out_role, {}}},
                     [d](Backend& be, const std::vector<View>& b) { be.mlp_backward_data(d, b[0], b[1], b[2], b[3]); }});
    for (uint32_t acc : {0u, 1u}) {
      if (h && !acc) continue;  // fp16: accumulating only
      const MlpGradParams g{n, in, out, in + pad, out + pad, acc, h & kHalfIn};
      cases.push_back({"mlp_backward_weights", v + (acc ? " accumulate" : ""), Parity::Exact, 0, "",
                       {{no, Role::In, {}}, {slots(ni, hi), Role::In, fill(hi, 1.f)}, {p.weights(), acc ? Role::InOut : Role::Out, {}}},
                       [g](Backend& be, const std::vector<View>& b) { be.mlp_backward_weights(g, b[0], b[1], b[2]); }});
    }
  }
  // Fused MLPs: the Object MLP of the paper (8 x 256) and of the small preset over a partial
  // last tile, the Motion MLP (2 x 64 to 2), a single point and the widest layers allowed.
  // fp16 storage: weights and hidden layers as halves (the first and last fp32 cases' shapes).
  for (auto [n, in, width, depth, out, half] :
       {std::array<uint32_t, 6>{1, 1, 1, 1, 1, 0}, {300, 14, 256, 8, 1, 0}, {1001, 14, 64, 4, 3, 0}, {517, 11, 64, 2, 2, 0},
        {40, 256, 256, 1, 256, 0}, {1, 1, 2, 1, 1, 1}, {300, 14, 256, 8, 1, 1}, {1001, 14, 64, 4, 3, 1}, {517, 11, 64, 2, 2, 1}}) {
    const MlpFusedParams p{n, in, width, depth, out, half};
    const std::string v = std::to_string(n) + " x " + std::to_string(in) + " -> " + std::to_string(depth) + " x " +
                          std::to_string(width) + " -> " + std::to_string(out) + (half ? " fp16" : "");
    const BufSpec::Fill w_fill = half ? BufSpec::Fill(halves(-0.5f, 0.5f)) : BufSpec::Fill();
    const BufSpec::Fill a_fill = half ? BufSpec::Fill(halves(-1.f, 1.f)) : BufSpec::Fill();
    // The ReLUs' inputs from N(0, 1)-like weights keep about half of each layer alive.
    cases.push_back({"mlp_fused_forward", v, Parity::Exact, 0, "",
                     {{size_t(n) * in, Role::In, {}}, {p.weight_slots(), Role::In, w_fill}, {p.acts(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_forward(p, b[0], b[1], b[2]); }});
    // deltas: the last region is read, the rest written (InOut keeps the check honest about both).
    cases.push_back({"mlp_fused_backward", v, Parity::Exact, 0, "",
                     {{p.weight_slots(), Role::In, w_fill}, {p.acts(), Role::In, a_fill}, {p.deltas(), Role::InOut, {}},
                      {size_t(n) * in, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_backward(p, b[0], b[1], b[2], b[3]); }});
  }
  // Every layer's weight gradient in one op: one frame, two and three frames (the batched step),
  // with and without accumulating onto an earlier gradient, the widest layers allowed.
  for (auto [n, in, width, depth, out, frames, acc, half] :
       {std::array<uint32_t, 8>{1, 1, 1, 1, 1, 1, 0, 0}, {300, 14, 256, 8, 1, 1, 1, 0}, {1002, 14, 64, 4, 3, 2, 0, 0},
        {519, 11, 64, 2, 2, 3, 1, 0}, {40, 256, 256, 1, 256, 2, 0, 0}, {1024, 14, 64, 2, 3, 2, 1, 0},
        {300, 14, 256, 8, 1, 1, 1, 1}, {1002, 14, 64, 4, 3, 2, 0, 1}, {519, 11, 64, 2, 2, 3, 1, 1}}) {
    const MlpFusedGradParams p{{n, in, width, depth, out, half}, frames, acc};
    const std::string v = std::to_string(frames) + " frame(s) x " + std::to_string(n / frames) + " x " + std::to_string(in) +
                          " -> " + std::to_string(depth) + " x " + std::to_string(width) + " -> " + std::to_string(out) +
                          (acc ? " accumulate" : "") + (half ? " fp16" : "");
    const BufSpec::Fill a_fill = half ? BufSpec::Fill(halves(-1.f, 1.f)) : BufSpec::Fill();
    cases.push_back({"mlp_fused_backward_weights", v, Parity::Exact, 0, "",
                     {{p.net.deltas(), Role::In, {}}, {p.net.act_offset(depth), Role::In, a_fill}, {size_t(n) * in, Role::In, {}},
                      {p.net.weights(), acc ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_backward_weights(p, b[0], b[1], b[2], b[3]); }});
  }
  // The output activation, z from -8 to 8 (saturation on both sides) at 1 and 3 channels.
  for (auto [n, ch, kind] : {std::array<uint32_t, 3>{1, 1, 0}, {4099, 1, 0}, {1000, 3, 0}, {4099, 1, 1}, {1000, 3, 2}}) {
    const InrOutputParams p{n, ch, 1.7f, kind};
    const size_t e = size_t(n) * ch;
    auto wide = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& x : d) x = rng.uniform(-8.f, 8.f);
    };
    const std::string v = std::to_string(n) + " x " + std::to_string(ch) + " kind " + std::to_string(kind);
    cases.push_back({"inr_output", v, Parity::Exact, 0, "", {{e, Role::In, wide}, {e, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.inr_output(p, b[0], b[1]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"inr_output_backward", v, Parity::Exact, 0, "",
                     {{e, Role::In, wide}, {e, Role::In, {}}, {e, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.inr_output_backward(p, b[0], b[1], b[2]); }});
    cases.back().device_bound = kDeviceBound;
  }
  // Adam at step 1 and step 1000 (bias corrections 10 / 1000 and 1.58 / 1.58), v >= 0.
  for (auto [n, c1, c2] : {std::array<float, 3>{1, 10.f, 1000.f}, {100003, 1.58f, 1.58f}}) {
    const AdamParams p{uint32_t(n), 1e-3f, 0.9f, 0.999f, 1e-8f, c1, c2};
    auto nonneg = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& x : d) x = rng.uniform(0.f, 1.f);
    };
    cases.push_back({"adam", "n=" + std::to_string(p.n) + " c1=" + num(c1), Parity::Exact, 0, "",
                     {{p.n, Role::In, {}}, {p.n, Role::InOut, {}}, {p.n, Role::InOut, {}}, {p.n, Role::InOut, nonneg}},
                     [p](Backend& be, const std::vector<View>& b) { be.adam(p, b[0], b[1], b[2], b[3]); }});
    cases.back().device_bound = kDeviceBound;
  }
}

}  // namespace stinr::cases
