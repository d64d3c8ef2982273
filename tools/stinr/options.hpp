#pragma once
// Strict options for the commands: every option is absent (std::optional) or valid. A bad
// value is BadInput naming the option, the value, the accepted range and, when it came from
// --config, the file; an option that does not apply to the chosen mode is refused by name.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/settings.hpp"

namespace stinr::cli {

// main() hands over the command line, so messages can say where a value came from.
void remember_args(const std::vector<std::string>& a);
// The arguments after the program's name, as remembered.
std::vector<std::string> original_args();
// The --config file given on the command line ("" when none).
std::string config_file();
// "" when `flag` appears on the command line, else " (from the config file F)".
std::string origin(const std::string& flag);

// Every numeric option of `app` and its subcommands reads its value strictly, before CLI11
// converts it: an empty value, surrounding spaces, hexadecimal, a leading zero ("010", which C
// reads as octal 8) or a fraction where an integer is wanted, and a sign on an unsigned value
// ("--seed -1", which would wrap to 1.8e19) are errors naming the option.
void strict_numbers(CLI::App& app);

// An option stored only when given (from the command line or the config file).
template <class T>
CLI::Option* add_optional(CLI::App* cmd, const std::string& flag, std::optional<T>& v, const std::string& desc) {
  return cmd->add_option_function<T>(flag, [&v](const T& x) { v = x; }, desc);
}

// Interval checks (core/settings.hpp): "--flag V: must be a finite number in (lo, hi]" and the like.
template <class T>
void check_in(const std::string& flag, const std::optional<T>& v, const Interval& r) {
  if (v && !r.holds(double(*v)))
    bad_input(flag + " " + num(double(*v)) + origin(flag) + ": must be " +
              (std::is_floating_point_v<T> ? "a finite number" : "an integer") + " in " + r.str());
}

// The flag of a library setting ("lr_object" -> "--lr-object").
std::string flag_of(const std::string& setting);
// A library SettingError in the command line's words: its flag, the value and where it came from.
std::string setting_message(const SettingError& e);

// Refuses `flag` when it was given but does not apply ("--tv applies to fista, ... only").
void refuse_unless(bool applies, bool given, const std::string& flag, const std::string& where);

}  // namespace stinr::cli
