// The same record as json_ours.cpp with nlohmann::ordered_json (tools/bench/json_compare.sh).
#include <nlohmann/json.hpp>
#include <chrono>
#include <cstdio>
int main() {
  auto t0 = std::chrono::steady_clock::now();
  size_t total = 0;
  for (int rep = 0; rep < 2000; ++rep) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (int i = 0; i < 60; ++i) j["key_" + std::to_string(i)] = 0.1 * i + rep;
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (int i = 0; i < 200; ++i) a.push_back(double(i) / 7);
    j["history"] = a; j["name"] = "stinr reconstruct"; j["nan"] = 0.0 / 0.0;
    const std::string s = j.dump(2);
    total += s.size();
    auto back = nlohmann::ordered_json::parse(s);
    total += back.size();
  }
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("nlohmann: %.3f ms per dump+parse (%zu)\n", ms / 2000, total);
}
