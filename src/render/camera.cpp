#include "render/camera.hpp"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.hpp"

namespace aiw {

const char* view_name(View v) {
  switch (v) {
    case View::Front: return "front";
    case View::Back: return "back";
    default: return "side";
  }
}

View parse_view(const std::string& name) {
  if (name == "front") return View::Front;
  if (name == "back") return View::Back;
  if (name == "side") return View::Side;
  fail(ErrorKind::Usage, "unknown view '" + name + "': use front, back, side or all");
}

Camera frame_camera(View view, const glm::vec3& box_min, const glm::vec3& box_max, int width, int height,
                    float margin) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  const glm::vec3 dir = view == View::Front  ? glm::vec3(0, 0, 1)
                        : view == View::Back ? glm::vec3(0, 0, -1)
                                             : glm::vec3(1, 0, 0);
  const glm::vec3 up(0, 1, 0);
  const glm::vec3 center = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-6f);
  const glm::mat4 view_m = glm::lookAtRH(center + dir * (2.0f * radius), center, up);
  // Extent of the box's corners in view space.
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 p(c & 1 ? box_max.x : box_min.x, c & 2 ? box_max.y : box_min.y, c & 4 ? box_max.z : box_min.z);
    const glm::vec2 q = glm::vec2(view_m * glm::vec4(p, 1.0f));
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  const glm::vec2 mid = 0.5f * (lo + hi);
  const float aspect = float(width) / float(std::max(height, 1));
  const float hx = std::max(0.5f * (hi.x - lo.x), 1e-6f), hy = std::max(0.5f * (hi.y - lo.y), 1e-6f);
  const float half_h = std::max(hy, hx / aspect) * (1.0f + margin), half_w = half_h * aspect;
  const glm::mat4 proj =
      glm::orthoRH_ZO(mid.x - half_w, mid.x + half_w, mid.y - half_h, mid.y + half_h, radius * 0.98f, radius * 3.02f);
  glm::mat4 flip(1.0f);
  flip[1][1] = -1.0f;  // Vulkan clip space has y down
  cam.view_proj = flip * proj * view_m;
  cam.to_camera = dir;
  const glm::vec3 right = glm::normalize(glm::cross(up, dir));
  cam.to_light = glm::normalize(-0.45f * right + 0.6f * up + 1.0f * dir);
  return cam;
}

glm::vec2 project_to_pixel(const Camera& cam, const glm::vec3& p) {
  const glm::vec4 c = cam.view_proj * glm::vec4(p, 1.0f);
  return {(c.x / c.w * 0.5f + 0.5f) * float(cam.width), (c.y / c.w * 0.5f + 0.5f) * float(cam.height)};
}

}  // namespace aiw
