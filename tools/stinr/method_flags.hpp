#pragma once
// The methods' options on the command line, from the library's table (pipeline/option_table.hpp):
// a flag per row ("--lr-object" for lr_object) in its help group, and the refusal of one the
// chosen method does not take. The CLI describes none of them itself.
#include <CLI/CLI.hpp>

#include <map>
#include <string>

#include "pipeline/option_table.hpp"

namespace stinr::cli {

struct MethodFlags {
  std::map<std::string, pipeline::OptionValue> given;  // by option name, as parsed
  bool has(const std::string& name) const { return given.count(name) > 0; }
};

// The table's options of `group` ("Method", "INR", "UDN"), each in the help group `title`.
void add_method_flags(CLI::App* cmd, MethodFlags& f, const std::string& group, const std::string& title);
// `method`'s options from the flags given: BadInput naming the flag when the method does not
// take one ("--tv: applies to fista, fista-avg, admm and inr only").
pipeline::Options method_options(const MethodFlags& f, const std::string& method);

}  // namespace stinr::cli
