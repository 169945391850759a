// The credit line BodyParts3D's licence (CC BY-SA 2.1 JP) asks for, written into every file derived
// from it: the template's joints, fitted manifests, the template's and the shoulder example's meshes.
#pragma once

namespace aiw {

inline constexpr const char* kBodyParts3DCredit =
    "BodyParts3D, (c) The Database Center for Life Science licensed under CC Attribution-Share Alike 2.1 Japan";

}  // namespace aiw
