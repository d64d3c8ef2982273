#pragma once
// Procedural scene classes for the quality benchmark (`stinr bench scenes`, docs/quality.md):
// seeded videos with their true motion, drawn from the classes of motion a lensless microscope
// or camera meets, so that defaults are chosen on scenes nobody drew by hand. No I/O.
//
//   translate  one bright textured object drifting across the field
//   rotate     a textured elongated object turning by 40-100 degrees
//   deform     a textured blob growing and wobbling (non-rigid)
//   thin       a still textured body with thin beating flagella (1-2 px wide)
//   movers     2-4 textured objects on independent paths, crossing the field
//   still      a few textured objects, not moving
//
// Every object has a texture (a sum of plane waves of periods 4-16 px), a colour (or its grey
// value when mono) and a brightness; a third of the moving scenes and half of the still ones lie
// on a dim background that does not move, textured more smoothly (periods of 12-40 px). Values
// in [0, 1], antialiased over one pixel.
// Coordinates: pixel units, pixel centres at (x + 0.5, y + 0.5).
#include <cstdint>
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr {

const std::vector<std::string>& scene_classes();

struct SceneCase {
  std::string klass;  // one of scene_classes()
  int frames = 12, channels = 1, height = 72, width = 96;
  uint64_t seed = 1;  // every shape, path, texture and colour
};

struct ProceduralScene {
  Video frames;             // frames x channels x H x W, [0, 1]
  // The reference field to frame 0 (inr/motion_field.hpp): pixel p of frame f shows the point
  // that frame 0 shows at p + (dx, dy), in pixels; frames x 2 x H x W. Zero where nothing moves
  // (the still background, a still body, the still class); a moving object's field is its own
  // motion wherever it is drawn on top.
  Video motion;
  std::string description;  // what was drawn, in words
};

// BadInput for an unknown class (listing the known ones), frames outside 1..10000, channels other
// than 1 or 3, or sides outside 16..4096. Same case, same bits.
ProceduralScene procedural_scene(const SceneCase& c);

}  // namespace stinr
