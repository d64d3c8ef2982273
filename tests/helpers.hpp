#pragma once
// Shared by the tests: the backends to run on (the CPU always, Vulkan when a device is there).
#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr::test {

// The CPU backend, and the Vulkan backend when one opens (validation on under ctest).
std::vector<Backend*> backends();
Backend& cpu();
Backend* vulkan();  // null without a usable Vulkan device
std::string tmp_dir(const std::string& name);  // a fresh folder under the build tree

// Solves M x = v (M dense, n x n, row-major, non-singular) by Gaussian elimination with
// partial pivoting, in double: the exact answers the iterative solvers are checked against.
std::vector<double> dense_solve(std::vector<double> M, std::vector<double> v, int n);
// A random non-negative single-channel PSF summing to 1.
Video random_psf(int h, int w, uint64_t seed);

}  // namespace stinr::test
