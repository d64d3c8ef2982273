#pragma once
// The INR's options by name (the Python module's keyword names, the command line's flags with
// '-' for '_'), set from text: what `stinr bench scenes --set NAME=VALUE` uses to run a variant
// of the default.
#include <string>
#include <vector>

#include "pipeline/options.hpp"

namespace stinr::pipeline {

// The names set_inr_option takes.
const std::vector<std::string>& inr_option_names();
// Sets one field from its text ("true"/"false"/"on"/"off" for switches). SettingError naming the
// option when the name is unknown (listing the known ones) or the text does not parse; ranges are
// checked where the options are used (inr_config).
void set_inr_option(InrOptions& o, const std::string& name, const std::string& value);

}  // namespace stinr::pipeline
