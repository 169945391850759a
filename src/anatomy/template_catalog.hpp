// The full-body anatomy template's catalog: every part aiw ships in data/anatomy/bodyparts3d_fullbody/
// (docs/anatomy-fit.md), what it is made of in the BodyParts3D 4.0 full-body set, and what it is for.
//
// A part is one bone or one muscle group, one OBJ file. Bones are kept one file per bone (vertebrae
// and ribs each on their own, so that a character's spine joints can each take their own levels);
// the hand and the foot are split into the hand or foot proper (carpals/tarsals and metacarpals/
// metatarsals) and the digits (phalanges), so a rig with finger or toe joints keeps them. Muscles are
// merged into 29 groups per side (a manifest holds at most 64 muscles): the muscles of one group lie
// side by side, act on the same joint and get the same pass penalties (the "full-body" β preset).
//
// Group names (`group`) are what the fit and the β preset work with: bone groups head, jaw, neck,
// thorax, lumbar, pelvis, clavicle, scapula, humerus, forearm, hand, fingers, femur, patella, shank,
// foot, toes; muscle groups as in kMuscleGroups. `level` places axial bones on the spine (skull,
// C1..C7, T1..T12, L1..L5, S1): ribs take their vertebra's level, the sternum and the costal
// cartilages T4, the pelvis S1.
#pragma once
#include <string>
#include <vector>

namespace aiw {

enum class PartKind { Bone, Muscle };

struct CatalogSource {
  std::string file;            // path in the BodyParts3D full-body folder, e.g. "bones/FMA23130_Right_humerus.obj"
  std::string groups_with;     // keep only OBJ groups ("g" lines) whose name contains this (empty: all)
  std::string groups_without;  // drop OBJ groups whose name contains this (empty: none)
};

struct CatalogPart {
  std::string name;  // "Right humerus", "Right quadriceps", "Sternum"
  PartKind kind = PartKind::Bone;
  char side = 'M';    // 'R', 'L' or 'M' (midline)
  std::string group;  // bone or muscle group, see above
  std::string level;  // spine level of axial bones, "" for the rest
  std::vector<CatalogSource> sources;
  // The file the part is shipped as, relative to the template folder: bones/<snake_name>.obj or
  // muscles/<snake_name>.obj.
  std::string file() const;
};

// Every part, bones first (axial from the skull down, then each side's limbs), then muscles; right
// side before left. The order is the order of the template's parts everywhere.
const std::vector<CatalogPart>& template_catalog();

// The muscle groups of one side, in catalog order, with the BodyParts3D muscles each is made of.
struct MuscleGroup {
  std::string group;                 // "quadriceps"
  std::string title;                 // "Quadriceps" (the part is "Right quadriceps")
  std::vector<std::string> muscles;  // BodyParts3D file stems without the side, e.g. "rectus_femoris"
};
const std::vector<MuscleGroup>& muscle_groups();

// A name as a file stem: lower case, every run of other characters one '_' ("Right first rib" ->
// "right_first_rib").
std::string snake_case(const std::string& name);

// The spine levels from the top: skull, C1..C7, T1..T12, L1..L5, S1. Index in this list = level order.
const std::vector<std::string>& spine_levels();
int spine_level_index(const std::string& level);  // -1 when not a level

}  // namespace aiw
