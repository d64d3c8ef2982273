#include "core/version.hpp"

#include "stinr_version.hpp"  // generated at build time (cmake/StinrVersion.cmake)

namespace stinr {

std::string version() { return STINR_VERSION; }
std::string commit() { return STINR_COMMIT; }
std::string version_line() { return "stinr " + version() + " (commit " + commit() + ")"; }

}  // namespace stinr
