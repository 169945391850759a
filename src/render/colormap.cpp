#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace aiw {

glm::vec3 heat_color(float weight) {
  static const glm::vec3 stops[5] = {
      {0.10f, 0.20f, 0.85f}, {0.0f, 0.80f, 0.90f}, {0.15f, 0.80f, 0.15f}, {0.95f, 0.90f, 0.05f}, {0.90f, 0.05f, 0.05f}};
  const float t = std::clamp(weight, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(int(t), 3);
  return glm::mix(stops[i], stops[i + 1], t - float(i));
}

glm::vec3 bone_color(int n) {
  const float h = std::fmod(float(n) * 0.618034f + 0.05f, 1.0f) * 6.0f;
  const float s = 0.70f, v = (n / 2) % 2 ? 0.75f : 0.98f;
  const int i = int(h) % 6;
  const float f = h - std::floor(h);
  const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

Rgb to_rgb(const glm::vec3& c) {
  auto b = [](float x) { return uint8_t(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); };
  return {b(c.x), b(c.y), b(c.z)};
}

}  // namespace aiw
