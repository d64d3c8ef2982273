#include "options.hpp"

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

}  // namespace stinr::cli
