#include "pipeline/option_names.hpp"

#include <cstdlib>
#include <functional>
#include <utility>

#include "core/settings.hpp"

namespace stinr::pipeline {
namespace {

template <class T>
T parse(const std::string& name, const std::string& v) {
  char* end = nullptr;
  if constexpr (std::is_same_v<T, std::string>) {
    return v;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (v == "true" || v == "on" || v == "1") return true;
    if (v == "false" || v == "off" || v == "0") return false;
    bad_setting(name, "'" + v + "'", "expected on or off");
  } else if constexpr (std::is_floating_point_v<T>) {
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end) bad_setting(name, "'" + v + "'", "expected a number");
    return T(d);
  } else {
    const long long i = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end) bad_setting(name, "'" + v + "'", "expected an integer");
    return T(i);
  }
}

using Setter = std::function<void(InrOptions&, const std::string&, const std::string&)>;
template <class T>
Setter field(std::optional<T> InrOptions::*m) {
  return [m](InrOptions& o, const std::string& n, const std::string& v) { o.*m = parse<T>(n, v); };
}

const std::vector<std::pair<std::string, Setter>>& table() {
  static const std::vector<std::pair<std::string, Setter>> t = {
      {"preset", field(&InrOptions::preset)},
      {"motion", field(&InrOptions::motion)},
      {"iters", field(&InrOptions::iters)},
      {"frames_per_step", field(&InrOptions::frames_per_step)},
      {"enc_max_freq", field(&InrOptions::enc_max_freq)},
      {"t_levels", field(&InrOptions::t_levels)},
      {"motion_xy_levels", field(&InrOptions::motion_xy_levels)},
      {"object_grid", field(&InrOptions::object_grid)},
      {"motion_grid", field(&InrOptions::motion_grid)},
      {"lr_grid", field(&InrOptions::lr_grid)},
      {"lr_object", field(&InrOptions::lr_object)},
      {"lr_motion", field(&InrOptions::lr_motion)},
      {"lr_decay", field(&InrOptions::lr_decay)},
      {"ema", field(&InrOptions::ema)},
      {"coarse_to_fine", field(&InrOptions::coarse_to_fine)},
      {"output", field(&InrOptions::output)},
      {"precision", field(&InrOptions::precision)},
      {"window", field(&InrOptions::window)},
      {"patience", field(&InrOptions::patience)},
      {"holdout", field(&InrOptions::holdout)},
      {"warm_start", field(&InrOptions::warm_start)},
      {"seed", field(&InrOptions::seed)},
      {"tv", field(&InrOptions::tv)},
      {"tv_factor", field(&InrOptions::tv_factor)},
      {"motion_prior", field(&InrOptions::motion_prior)},
      {"motion_tv", field(&InrOptions::motion_tv)},
      {"motion_gate", field(&InrOptions::motion_gate)},
  };
  return t;
}

}  // namespace

const std::vector<std::string>& inr_option_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& e : table()) v.push_back(e.first);
    return v;
  }();
  return n;
}

void set_inr_option(InrOptions& o, const std::string& name, const std::string& value) {
  for (const auto& e : table())
    if (e.first == name) return e.second(o, name, value);
  std::string list;
  for (const auto& e : table()) list += (list.empty() ? "" : ", ") + e.first;
  bad_setting(name, "'" + value + "'", "is not an INR option; the options: " + list);
}

}  // namespace stinr::pipeline
