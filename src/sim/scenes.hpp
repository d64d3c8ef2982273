#pragma once
// Built-in ground-truth videos for simulation, drawn from signed distances with one-pixel
// antialiasing, values in [0, 1] on a black background. Time runs from 0 (first frame) to 1
// (last). Coordinates are isotropic: the shorter image side spans 1.
//   hydra   a static body with six tentacles that wave non-rigidly (the wave travels along
//           each tentacle; amplitude grows towards the tip), like the paper's 25-frame hydra
//   duck    a textured duck approaching the camera: it grows from 55% to 100% of its size
//   hand    a rigid hand shape translating and rotating (by 0.7 rad over the video)
//   static  the test chart, unchanged over time
// and the procedural classes of sim/procedural.hpp (translate, rotate, deform, thin, movers,
// still), each a family of scenes drawn from the seed.
#include <cstdint>
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr {

const std::vector<std::string>& scene_names();

// BadInput for an unknown name (listing the known ones), frames < 1, channels other than 1 or
// 3, or a size below 16 or above 4096. The seed varies the hydra's tentacles and the textures.
Video render_scene(const std::string& name, int frames, int channels, int height, int width, uint64_t seed);

// The true motion of a built-in scene, as a reference field relative to frame 0
// (inr/motion_field.hpp): frames x 2 x H x W, where pixel p of frame f shows the point that
// frame 0 shows at p + (dx, dy), in pixels. Frame 0 and the static scene are zero. The duck's
// scaling and the hand's rigid motion continue over the background; the hydra's body and
// background are zero, its tentacles carry their segments' motion. Same checks as render_scene.
Video scene_motion(const std::string& name, int frames, int height, int width, uint64_t seed);

}  // namespace stinr
