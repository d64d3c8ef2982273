#pragma once
// Shared by the tests: the backends to run on (the CPU always, Vulkan when a device is there).
#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"

namespace stinr::test {

// The CPU backend, and the Vulkan backend when one opens (validation on under ctest).
std::vector<Backend*> backends();
Backend& cpu();
Backend* vulkan();  // null without a usable Vulkan device
std::string tmp_dir(const std::string& name);  // a fresh folder under the build tree

}  // namespace stinr::test
