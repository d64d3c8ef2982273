#include "options.hpp"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <vector>

namespace stinr::cli {
namespace {
std::vector<std::string>& args() {
  static std::vector<std::string> a;
  return a;
}
}  // namespace

std::vector<std::string> original_args() { return args(); }

void remember_args(const std::vector<std::string>& a) { args() = a; }

std::string config_file() {
  const auto& a = args();
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--config" && i + 1 < a.size()) return a[i + 1];
    if (a[i].rfind("--config=", 0) == 0) return a[i].substr(9);
  }
  return "";
}

std::string origin(const std::string& flag) {
  for (const std::string& s : args())
    if (s == flag || s.rfind(flag + "=", 0) == 0) return "";
  const std::string cfg = config_file();
  return cfg.empty() ? "" : " (from the config file " + cfg + ")";
}

std::string flag_of(const std::string& setting) {
  std::string f = "--" + setting;
  for (char& c : f) c = c == '_' ? '-' : c;
  return f;
}

std::string setting_message(const SettingError& e) {
  const std::string flag = flag_of(e.setting());
  return flag + " " + e.value() + origin(flag) + ": " + e.why();
}

void refuse_unless(bool applies, bool given, const std::string& flag, const std::string& where) {
  if (given && !applies) bad_input(flag + origin(flag) + ": applies to " + where + " only");
}

namespace {
// "" when `v` is a plain decimal integer (unsigned: without '-'), else why not.
std::string integer_problem(const std::string& v, bool is_unsigned) {
  size_t i = v.size() > 0 && (v[0] == '+' || v[0] == '-') ? 1 : 0;
  if (is_unsigned && !v.empty() && v[0] == '-') return "'" + v + "': must not be negative";
  if (i == v.size()) return "'" + v + "': expected an integer";
  for (size_t k = i; k < v.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(v[k]))) return "'" + v + "': expected a whole number in decimal digits";
  if (v[i] == '0' && v.size() > i + 1) return "'" + v + "': a leading zero (C would read it as octal); write it without";
  // Past 64 bits the conversion saturates (2^64 would become 18446744073709551615): refused.
  const char* b = v.data() + (v[0] == '+' ? 1 : 0);
  std::errc ec;
  if (is_unsigned) {
    uint64_t x = 0;
    ec = std::from_chars(b, v.data() + v.size(), x).ec;
  } else {
    int64_t x = 0;
    ec = std::from_chars(b, v.data() + v.size(), x).ec;
  }
  if (ec == std::errc::result_out_of_range) return "'" + v + "': out of range (more than 64 bits)";
  return "";
}
}  // namespace

void strict_numbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string t = opt->get_type_name();
    const bool is_unsigned = t.rfind("UINT", 0) == 0, integer = is_unsigned || t.rfind("INT", 0) == 0;
    const bool real = t.rfind("FLOAT", 0) == 0 || t.rfind("NUMBER", 0) == 0;
    if (!integer && !real) continue;
    const std::string flag = opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front();
    opt->check(CLI::Validator(
        [integer, is_unsigned, flag](std::string& v) -> std::string {
          std::string why;
          if (v.empty()) why = "an empty value: give a number";
          else if (std::isspace(static_cast<unsigned char>(v.front())) || std::isspace(static_cast<unsigned char>(v.back())))
            why = "'" + v + "': spaces around the number";
          else if (integer) why = integer_problem(v, is_unsigned);
          else if (v.find_first_of("xX") != std::string::npos) why = "'" + v + "': hexadecimal; write the number in decimal";
          return why.empty() ? why : why + origin(flag);
        },
        "", "strict number"));
  }
  for (CLI::App* sub : app.get_subcommands({})) strict_numbers(*sub);
}

}  // namespace stinr::cli
