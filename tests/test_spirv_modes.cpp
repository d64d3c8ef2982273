// The float-control edit of SPIR-V modules (src/host/spirv_modes.cpp), on every embedded
// shader: unchanged without modes; with them, each entry point carries each mode once, the
// module still validates (spirv-val, where installed) and nothing else moved.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "helpers.hpp"
#include "host/spirv_modes.hpp"
#include "stinr_spirv.hpp"

using namespace stinr;

namespace {
// (opcode, operands) of every instruction.
std::vector<std::vector<uint32_t>> instructions(const std::vector<uint32_t>& w) {
  std::vector<std::vector<uint32_t>> out;
  for (size_t i = 5; i < w.size(); i += w[i] >> 16) out.emplace_back(w.begin() + long(i), w.begin() + long(i + (w[i] >> 16)));
  return out;
}
bool has_spirv_val() { return std::system("command -v spirv-val >/dev/null 2>&1") == 0; }
}  // namespace

TEST_CASE("float modes: no request leaves a module as it is") {
  for (const auto& m : spirv::modules) {
    const auto w = vk::with_float_modes(m.words, m.count, {});
    CHECK(w == std::vector<uint32_t>(m.words, m.words + m.count));
  }
}

TEST_CASE("float modes: every shader gets each mode once, after its entry point, and still validates") {
  const bool validate = has_spirv_val();
  if (!validate) MESSAGE("spirv-val not installed: structure checked, validation skipped");
  const std::string dir = test::tmp_dir("spirv_modes");
  vk::FloatModes all;
  all.sz_inf_nan = all.denorm_preserve = all.rte = true;
  for (const auto& m : spirv::modules) {
    CAPTURE(m.name);
    const auto w = vk::with_float_modes(m.words, m.count, all);
    // 3 capabilities (2 words), the extension (1 + 6 words), 3 modes (4 words).
    REQUIRE(w.size() == m.count + 3 * 2 + 7 + 3 * 4);
    int caps = 0, exts = 0, modes = 0;
    bool seen_entry = false, modes_after_entry = true;
    for (const auto& ins : instructions(w)) {
      const uint32_t op = ins[0] & 0xffffu;
      if (op == 17 && ins[1] >= 4464 && ins[1] <= 4467) ++caps;
      if (op == 10 && std::string(reinterpret_cast<const char*>(&ins[1])) == "SPV_KHR_float_controls") ++exts;
      if (op == 15) seen_entry = true;
      if (op == 16 && ins[2] >= 4459 && ins[2] <= 4462) {
        ++modes;
        modes_after_entry = modes_after_entry && seen_entry;
        CHECK(ins[3] == 32u);
      }
    }
    CHECK(caps == 3);
    CHECK(exts == 1);
    CHECK(modes == 3);
    CHECK(modes_after_entry);
    if (validate) {
      const std::string path = dir + "/" + m.name + ".spv";
      std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(w.data()), std::streamsize(w.size() * 4));
      const std::string cmd = "spirv-val --target-env vulkan1.1 " + path;
      CHECK_MESSAGE(std::system(cmd.c_str()) == 0, cmd);
    }
  }
}

TEST_CASE("float modes: a module that is not SPIR-V is refused") {
  const std::vector<uint32_t> junk{1, 2, 3, 4, 5, 6};
  CHECK_THROWS_AS(vk::with_float_modes(junk.data(), junk.size(), {true, false, false}), Error);
  std::vector<uint32_t> cut(spirv::modules[0].words, spirv::modules[0].words + 8);
  cut[5] = (100u << 16) | 17u;  // an instruction longer than the module
  CHECK_THROWS_AS(vk::with_float_modes(cut.data(), cut.size(), {true, false, false}), Error);
}
