#include "host/spirv_modes.hpp"

#include <cstring>
#include <utility>

#include "core/error.hpp"

namespace stinr::vk {

namespace {
constexpr uint32_t kMagic = 0x07230203u;
constexpr uint32_t kOpExtension = 10, kOpEntryPoint = 15, kOpExecutionMode = 16, kOpCapability = 17;
// Capability and execution-mode numbers of SPV_KHR_float_controls (SPIR-V 1.4 core).
constexpr uint32_t kCapDenormPreserve = 4464, kCapSignedZeroInfNanPreserve = 4466, kCapRoundingModeRTE = 4467;
constexpr uint32_t kModeDenormPreserve = 4459, kModeSignedZeroInfNanPreserve = 4461, kModeRoundingModeRTE = 4462;
constexpr const char* kExtension = "SPV_KHR_float_controls";

std::vector<uint32_t> string_words(const char* s) {
  const size_t len = std::strlen(s) + 1;  // with its NUL, padded with zeros to whole words
  std::vector<uint32_t> w((len + 3) / 4, 0u);
  std::memcpy(w.data(), s, len);
  return w;
}
}  // namespace

std::vector<uint32_t> with_float_modes(const uint32_t* words, size_t count, FloatModes m) {
  if (count < 5 || words[0] != kMagic) throw Error(ErrorKind::DeviceFailure, "not a SPIR-V module (bad magic number)");
  std::vector<uint32_t> in(words, words + count);
  if (!m.any()) return in;
  std::vector<std::pair<uint32_t, uint32_t>> modes;  // (capability, execution mode)
  if (m.sz_inf_nan) modes.push_back({kCapSignedZeroInfNanPreserve, kModeSignedZeroInfNanPreserve});
  if (m.denorm_preserve) modes.push_back({kCapDenormPreserve, kModeDenormPreserve});
  if (m.rte) modes.push_back({kCapRoundingModeRTE, kModeRoundingModeRTE});

  std::vector<uint32_t> out(in.begin(), in.begin() + 5);
  for (auto [cap, mode] : modes) {
    out.push_back((2u << 16) | kOpCapability);
    out.push_back(cap);
  }
  bool extension_done = false;
  std::vector<uint32_t> entries;  // entry-point ids, each given the modes after the last OpEntryPoint
  size_t i = 5;
  auto emit_extension = [&] {
    const auto s = string_words(kExtension);
    out.push_back(uint32_t(1 + s.size()) << 16 | kOpExtension);
    out.insert(out.end(), s.begin(), s.end());
    extension_done = true;
  };
  while (i < in.size()) {
    const uint32_t wc = in[i] >> 16, op = in[i] & 0xffffu;
    if (wc == 0 || i + wc > in.size()) throw Error(ErrorKind::DeviceFailure, "malformed SPIR-V module (instruction length)");
    if (!extension_done && op != kOpCapability) emit_extension();  // extensions follow all capabilities
    out.insert(out.end(), in.begin() + long(i), in.begin() + long(i + wc));
    if (op == kOpEntryPoint) entries.push_back(in[i + 2]);
    i += wc;
    const bool next_is_entry = i < in.size() && (in[i] & 0xffffu) == kOpEntryPoint;
    if (op == kOpEntryPoint && !next_is_entry) {
      for (uint32_t id : entries)
        for (auto [cap, mode] : modes) {
          out.insert(out.end(), {(4u << 16) | kOpExecutionMode, id, mode, 32u});
        }
    }
  }
  if (entries.empty()) throw Error(ErrorKind::DeviceFailure, "SPIR-V module without an entry point");
  return out;
}

}  // namespace stinr::vk
