#pragma once
// The version stinr was built as and the commit it was built from ("0.1.0", "1a2b3c4d5e6f" or
// "1a2b3c4d5e6f+dirty", "unknown" outside a git checkout): `stinr --version` and run records.
#include <string>

namespace stinr {

std::string version();
std::string commit();
// "stinr 0.1.0 (commit 1a2b3c4d5e6f)".
std::string version_line();

}  // namespace stinr
