#pragma once
// What makes a finished run a failure rather than a result (exit 3, Error Numerics, nothing
// written): non-finite values, a constant image, a data residual no better than the zero
// image's, or INR trajectories that left the image by far.
#include <string>

#include "core/video.hpp"
#include "pipeline/inr_run.hpp"

namespace stinr::pipeline {

void check_result(const std::string& method, const Video& rec, double residual, double zero_residual);

// Every tracked point finite and within 10 image sizes of the image.
void check_trajectories(const InrResult& r);

}  // namespace stinr::pipeline
