#include "method_flags.hpp"

#include <type_traits>

#include "core/error.hpp"
#include "options.hpp"

namespace stinr::cli {

void add_method_flags(CLI::App* cmd, MethodFlags& f, const std::string& group, const std::string& title) {
  for (const pipeline::OptionSpec& s : pipeline::option_table()) {
    if (group != s.group) continue;
    const std::string name = s.name, flag = flag_of(name);
    std::string help = pipeline::option_doc(s);
    if (group != "Method") {
      std::string m;
      for (const std::string& x : pipeline::option_methods(s)) m += (m.empty() ? "" : ", ") + x;
      help = m + ": " + help;
    }
    auto& given = f.given;
    CLI::Option* opt = nullptr;
    switch (pipeline::option_type(s)) {
      case 0: opt = cmd->add_option_function<int>(flag, [&given, name](const int& v) { given[name] = v; }, help); break;
      case 1: opt = cmd->add_option_function<float>(flag, [&given, name](const float& v) { given[name] = v; }, help); break;
      case 2: opt = cmd->add_option_function<double>(flag, [&given, name](const double& v) { given[name] = v; }, help); break;
      case 3:
        opt = cmd->add_option_function<std::string>(flag, [&given, name](const std::string& v) { given[name] = v; }, help);
        break;
      case 4:
        if (s.bare_flag) {
          opt = cmd->add_flag_callback(flag, [&given, name] { given[name] = true; }, help);
        } else {
          opt = cmd->add_option_function<std::string>(
              flag,
              [&given, name, flag](const std::string& v) {
                if (v != "on" && v != "off") bad_input(flag + " '" + v + "'" + origin(flag) + ": expected on or off");
                given[name] = v == "on";
              },
              help + " (on | off)");
        }
        break;
      default:
        opt = cmd->add_option_function<uint64_t>(flag, [&given, name](const uint64_t& v) { given[name] = v; }, help);
        break;
    }
    opt->group(title);
  }
}

pipeline::Options method_options(const MethodFlags& f, const std::string& method) {
  pipeline::Options o;
  o.method = method;
  // In the table's order, so the first refusal is the same whatever the order on the line.
  for (const pipeline::OptionSpec& s : pipeline::option_table()) {
    auto it = f.given.find(s.name);
    if (it == f.given.end()) continue;
    refuse_unless(pipeline::option_applies(s, method), true, flag_of(s.name), pipeline::option_takers(s));
  }
  for (const pipeline::OptionSpec& s : pipeline::option_table())
    if (auto it = f.given.find(s.name); it != f.given.end()) pipeline::set_option(o, s, it->second);
  return o;
}

}  // namespace stinr::cli
