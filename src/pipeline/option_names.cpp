#include "pipeline/option_names.hpp"

#include "core/settings.hpp"
#include "pipeline/option_table.hpp"

namespace stinr::pipeline {

const std::vector<std::string>& inr_option_names() {
  static const std::vector<std::string> n = options_of("inr");
  return n;
}

void set_inr_option(InrOptions& o, const std::string& name, const std::string& value) {
  const OptionSpec* s = find_option(name);
  if (!s || !option_applies(*s, "inr")) {
    std::string list;
    for (const std::string& e : inr_option_names()) list += (list.empty() ? "" : ", ") + e;
    bad_setting(name, "'" + value + "'", "is not an INR option; the options: " + list);
  }
  Options all;
  all.method = "inr";
  all.inr = o;
  set_option_text(all, name, value);
  o = all.inr;
}

}  // namespace stinr::pipeline
