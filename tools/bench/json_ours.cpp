// Timing stinr's JSON: a run record of 60 numbers and a 200-value array, written and read back 2000 times
// (tools/bench/json_compare.sh builds and runs it beside json_nlohmann.cpp).
#include "core/json.hpp"
#include <chrono>
#include <cstdio>
using namespace stinr;
int main() {
  auto t0 = std::chrono::steady_clock::now();
  size_t total = 0;
  for (int rep = 0; rep < 2000; ++rep) {
    Json j = Json::object();
    for (int i = 0; i < 60; ++i) j.set("key_" + std::to_string(i), 0.1 * i + rep);
    Json a = Json::array();
    for (int i = 0; i < 200; ++i) a.push(double(i) / 7);
    j.set("history", a).set("name", "stinr reconstruct").set("nan", 0.0 / 0.0);
    const std::string s = j.dump();
    total += s.size();
    Json back = Json::parse(s);
    total += back.fields().size();
  }
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("ours: %.3f ms per dump+parse (%zu)\n", ms / 2000, total);
}
