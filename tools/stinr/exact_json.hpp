#pragma once
// JSON fields read back exactly and checked, for the files stinr writes to be read again by
// another process (shard.json, the video's summary): floats as C99 hex strings ("%a"), which
// JSON numbers (%.9g) are not, and every value refused by name when missing or out of range.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "core/json.hpp"

namespace stinr::cli {

inline std::string hex_float(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

// The fields of one file: BadInput "WHERE: KEY WHAT" for a value that is missing or wrong.
class ExactFields {
 public:
  explicit ExactFields(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void bad(const std::string& key, const std::string& what) const { bad_input(where_ + ": " + key + " " + what); }
  const Json& at(const Json& j, const std::string& key) const {
    if (!j.has(key)) bad(key, "is missing");
    return j[key];
  }
  // A JSON number that is a whole number in [lo, hi].
  int whole(const Json& j, const std::string& key, double lo, double hi) const {
    const Json& v = at(j, key);
    const double x = v.number(NAN);
    if (v.type() != Json::Type::Number || !(x >= lo && x <= hi) || x != std::floor(x))
      bad(key, "is not a whole number in [" + std::to_string(long(lo)) + ", " + std::to_string(long(hi)) + "]");
    return int(x);
  }
  // A JSON number in [lo, hi].
  double number_in(const Json& j, const std::string& key, double lo, double hi) const {
    const Json& v = at(j, key);
    const double x = v.number(NAN);
    if (v.type() != Json::Type::Number || !(x >= lo && x <= hi)) {
      char b[64];
      std::snprintf(b, sizeof b, "is not a number in [%g, %g]", lo, hi);
      bad(key, b);
    }
    return x;
  }
  // A finite hex float string (`v` itself; `key` names it).
  double hex(const Json& v, const std::string& key) const {
    char* end = nullptr;
    const double x = std::strtod(v.str().c_str(), &end);
    if (v.type() != Json::Type::String || v.str().empty() || *end || !std::isfinite(x)) bad(key, "is not a finite hex float");
    return x;
  }
  double exact(const Json& j, const std::string& key) const { return hex(at(j, key), key); }
  // A hex float in [lo, hi] (`what` says the range in words: "a positive scale").
  double exact_in(const Json& j, const std::string& key, double lo, double hi, const std::string& what) const {
    const double x = exact(j, key);
    if (!(x >= lo && x <= hi)) bad(key, "is " + hex_float(x) + ", not " + what);
    return x;
  }
  // A hex float that is a whole number in [lo, hi].
  int exact_whole(const Json& j, const std::string& key, double lo, double hi) const {
    const double x = exact(j, key);
    if (x != std::floor(x) || x < lo || x > hi)
      bad(key, "is " + hex_float(x) + ", not a whole number in [" + std::to_string(long(lo)) + ", " + std::to_string(long(hi)) + "]");
    return int(x);
  }
  std::string text(const Json& j, const std::string& key) const {
    const Json& v = at(j, key);
    if (v.type() != Json::Type::String) bad(key, "is not a string");
    return v.str();
  }

 private:
  std::string where_;
};

}  // namespace stinr::cli
