// Camera framing of the preview: orthographic views of an axis-aligned box, framed automatically.
//
// Convention (glTF: +Y up, a character faces +Z): View::Front looks down -Z from the +Z side (you see
// the character's face, its right hand on the image's left); View::Back looks down +Z from -Z;
// View::Side looks down -X from the +X side (the character's left side; it faces the image's left).
// The box is fitted into the image with `margin` (a fraction of the half-extent) on the tighter axis
// and centred. view_proj maps world to Vulkan clip space (y down, depth 0..1 near..far).
#pragma once
#include <glm/glm.hpp>
#include <string>

namespace aiw {

enum class View { Front, Back, Side };

const char* view_name(View v);
View parse_view(const std::string& name);  // "front" | "back" | "side"; throws Error(Usage)

struct Camera {
  glm::mat4 view_proj{1.0f};
  glm::vec3 to_camera{0, 0, 1};  // unit, world
  glm::vec3 to_light{0, 0, 1};   // unit, world: from the upper left of the viewer
  int width = 0, height = 0;     // the image the camera frames
};

Camera frame_camera(View view, const glm::vec3& box_min, const glm::vec3& box_max, int width, int height,
                    float margin = 0.08f);

// The pixel (x right, y down, continuous: pixel i covers [i, i+1)) of a world point.
glm::vec2 project_to_pixel(const Camera& cam, const glm::vec3& p);

}  // namespace aiw
