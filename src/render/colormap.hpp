// Colours of the weight pictures. heat_color: weight 0 -> blue, 0.25 cyan, 0.5 green, 0.75 yellow,
// 1 -> red (piecewise linear, clamped), so "hottest" = reddest. bone_color: a distinct colour for the
// n-th bone of a legend (hue steps of the golden angle, two brightness levels).
#pragma once
#include <glm/glm.hpp>

#include "render/image.hpp"

namespace aiw {

glm::vec3 heat_color(float weight);
glm::vec3 bone_color(int n);
Rgb to_rgb(const glm::vec3& c);

}  // namespace aiw
