#pragma once
// Numbers in messages: printf's %g (shortest of fixed and scientific, `digits` significant).
#include <cstdio>
#include <string>

namespace stinr {

inline std::string num(double v, int digits = 6) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace stinr
