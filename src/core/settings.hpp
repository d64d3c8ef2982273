#pragma once
// Checked settings for the library's options structs (src/pipeline/options.hpp): a value out
// of range is a SettingError naming the setting in the library's words ("lr_object"), the
// value and the accepted range. The command line turns the name into its flag
// ("--lr-object"); the Python module keeps it (the keyword argument's name).
#include <optional>
#include <string>
#include <type_traits>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {

class SettingError : public Error {
 public:
  SettingError(std::string setting, std::string value, std::string why)
      : Error(ErrorKind::BadInput, setting + " " + value + ": " + why),
        setting_(std::move(setting)), value_(std::move(value)), why_(std::move(why)) {}
  const std::string& setting() const { return setting_; }
  const std::string& value() const { return value_; }
  const std::string& why() const { return why_; }

 private:
  std::string setting_, value_, why_;
};

[[noreturn]] inline void bad_setting(const std::string& setting, const std::string& value, const std::string& why) {
  throw SettingError(setting, value, why);
}

// [lo, hi], (lo, hi], ... of finite numbers.
struct Interval {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  std::string str() const {  // appended piece by piece: GCC 12 warns (-Wrestrict, wrongly) on the chained +
    std::string t = lo_open ? "(" : "[";
    t += num(lo);
    t += ", ";
    t += num(hi);
    t += hi_open ? ")" : "]";
    return t;
  }
  bool holds(double v) const {
    return v == v && v - v == 0 && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

template <class T>
void check_setting(const std::string& setting, const std::optional<T>& v, const Interval& r) {
  if (v && !r.holds(double(*v)))
    bad_setting(setting, num(double(*v)),
                std::string("must be ") + (std::is_floating_point_v<T> ? "a finite number" : "an integer") + " in " + r.str());
}

}  // namespace stinr
