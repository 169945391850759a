// Preview pictures of a rigged glTF (docs/preview.md): the posed mesh (GPU linear blend skinning,
// gpu/lbs_gpu.hpp) rendered headless (render/offscreen.hpp) from front, back and side (render/camera.hpp
// gives the convention), shaded or coloured by weights, composed on the CPU into one sheet with labels
// and a legend (render/font.hpp), written as PNG.
//
// Sheet layout: one row per view; one column per (frame, weight set), frame-major (one pose and one
// weight set: the views side by side in one row instead). Every tile is
// width x height pixels under a one-line caption. All tiles of a view share one camera, framed on the
// union of every posed mesh's bounding box, so frames and weight sets line up.
// Colours: Shaded (one grey-blue), Bone (heat map of one joint's weight: blue 0 .. red 1, legend a colour
// bar), Dominant (each vertex the colour of its largest-weight joint, legend the names of the joints
// that dominate some vertex).
// Poses: the rest pose; or animation `animation` (name or index) at `time`; or a pose file on top of
// either; or `frames` > 0: that many frames evenly from the first to the last keyframe of the animation
// (the first animation when none is named).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "io/gltf_io.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "vk/vk_context.hpp"

namespace aiw {

enum class PreviewColor { Shaded, Dominant, Bone };
PreviewColor parse_preview_color(const std::string& name);  // shaded | dominant | bone; throws Error(Usage)

struct PreviewOptions {
  std::vector<View> views{View::Front};
  PreviewColor color = PreviewColor::Shaded;
  std::string bone;                  // PreviewColor::Bone: the joint's node name
  std::string animation;             // name or decimal index; empty: none (rest pose), or the first one with frames
  double time = 0.0;                 // seconds, with `animation` (clamped to its range)
  std::string pose_file;             // JSON pose file (rig/posing.hpp), applied on top
  int frames = 0;                    // > 0: a contact sheet of that many frames across the animation
  int width = 240, height = 320;     // one tile, pixels
  int supersample = 2;               // render at this factor and box-filter down (1: off)
  std::string title;                 // first line of the sheet; empty: file name and colour mode
  ContextOptions device;             // the Vulkan device, when `context` is null
  VulkanContext* context = nullptr;  // use this device (tests, or a caller that has one open)
};

// One weight set to show: influences per skinned primitive (same order as GltfDocument::primitives).
struct WeightSet {
  std::string label;
  std::vector<PrimitiveInfluences> influences;
};
// The document's own (original) influences. Throws Error(Input) when a primitive has none.
WeightSet original_weight_set(const GltfDocument& doc, const std::string& label = "");

// The sheet as a picture. `sets` non-empty; each must match the document's primitives and vertex counts
// (else Error(Input)). Unknown bone: Error(Usage) listing the joints. No device: Error(Device).
Image render_sheet_image(const GltfDocument& doc, const std::vector<WeightSet>& sets, const PreviewOptions& options);
// The sheet written to a PNG (Error(Output) when it cannot be written).
void render_sheet(const GltfDocument& doc, const std::vector<WeightSet>& sets, const PreviewOptions& options,
                  const std::string& png);
// The document's own weights.
void render_sheet(const GltfDocument& doc, const PreviewOptions& options, const std::string& png);

}  // namespace aiw
