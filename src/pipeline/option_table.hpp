#pragma once
// Every method's options, described once: a row per option (its name, the methods that take
// it, its type through the field it sets, its group and its text). From this table come the
// command line's flags, their help groups and the refusal of an option the method does not
// take (tools/stinr/cmd_reconstruct.cpp), the Python module's keyword arguments and their
// errors (python/module.cpp), `bench scenes --set NAME=VALUE`, the options a checkpoint
// records, and docs/options.md (checked against options_markdown() by a test).
//
// The name is the Python keyword (`lambda_` for `lambda`, a Python keyword) and, with '-' for
// '_', the command line's flag. A number's range is in its row too: check_option_ranges holds
// every given value against it (pipeline::check_options, before any work; SettingError names
// the option), and the command line's help and docs/options.md show it (option_doc). What depends on the
// data (frames per step against the video's length) or on several options together is checked
// where the options are used (inr_config, baseline_spec, udn_config).
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/settings.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::pipeline {

// Where an option's value lives in Options for a method: a pointer to its field, null (of the
// field's type) when the method does not take it.
using OptionField = std::variant<std::optional<int>*, std::optional<float>*, std::optional<double>*,
                                 std::optional<std::string>*, std::optional<bool>*, std::optional<uint64_t>*>;
// A value of any option's type.
using OptionValue = std::variant<int, float, double, std::string, bool, uint64_t>;

struct OptionSpec {
  const char* name;
  const char* group;  // the help's group: "Method", "INR" or "UDN"
  std::string doc;    // what it does and its default, in words (option_doc adds the range)
  OptionField (*field)(Options& o);  // for o.method
  std::optional<Interval> range;     // a number's accepted values (none: any, or checked in use)
  bool bare_flag = false;            // a switch given as a bare flag on the command line (else on | off)
  const char* note = "";             // added to the refusal ("udn fits each frame on its own")
};

const std::vector<OptionSpec>& option_table();
// The row's text with its range: "Adam learning rate ... (default the preset's); range (0, 1]".
std::string option_doc(const OptionSpec& s);
// Every value o holds for its method, against its row's range: SettingError naming the first
// option out of range.
void check_option_ranges(const Options& o);
// The row of `name` (a Python keyword: `lambda_` is `lambda`); null when there is none.
const OptionSpec* find_option(const std::string& name);
// The methods that take the option, in methods() order.
std::vector<std::string> option_methods(const OptionSpec& s);
bool option_applies(const OptionSpec& s, const std::string& method);
// The options `method` takes, by name.
std::vector<std::string> options_of(const std::string& method);
// "--method inr", "--method inr and udn", "fista, fista-avg, admm and inr": who takes it.
std::string option_takers(const OptionSpec& s);
// The option's value type: 0 int, 1 float, 2 double, 3 text, 4 switch, 5 unsigned (OptionField's order).
size_t option_type(const OptionSpec& s);
std::string option_type_name(const OptionSpec& s);  // "integer", "number", "text", "on | off", "unsigned"

// Sets the option in o (for o.method, which must take it: SettingError otherwise), from a value
// of its type or from text ("on"/"off"/"true"/"false" for switches; SettingError naming the option
// when the text does not parse).
void set_option(Options& o, const OptionSpec& s, const OptionValue& v);
void set_option_text(Options& o, const std::string& name, const std::string& text);
// The options o holds a value for (its method's), as name and text, in the table's order: what
// a checkpoint records and set_option_text reads back exactly (numbers as C99 hex floats).
std::vector<std::pair<std::string, std::string>> given_options(const Options& o);

// The options table in Markdown (docs/options.md's table).
std::string options_markdown();

}  // namespace stinr::pipeline
