#include "anatomy/template_catalog.hpp"

#include <algorithm>
#include <cctype>

namespace aiw {
namespace {

// Source files are named by the end of their file name in the BodyParts3D folder, lower case, after
// the FMA id: "{side}_humerus" is "..._Right_humerus.obj" or "..._Left_humerus.obj".
std::string sided(const std::string& pattern, char side) {
  std::string s = pattern;
  const size_t at = s.find("{side}");
  if (at != std::string::npos) s.replace(at, 6, side == 'R' ? "right" : "left");
  return s;
}

// "C" + 3 -> "C3" (built by append: GCC 12 warns falsely on "literal" + std::string).
std::string numbered(const char* prefix, int i) {
  std::string s(prefix);
  s.append(std::to_string(i));
  return s;
}

std::string side_word(char side) { return side == 'R' ? "Right " : side == 'L' ? "Left " : ""; }

void add_bone(std::vector<CatalogPart>& parts, const std::string& name, char side, const std::string& group,
              const std::string& level, const std::string& pattern, const std::string& with = "",
              const std::string& without = "") {
  CatalogPart p;
  p.name = side_word(side) + name;
  p.kind = PartKind::Bone;
  p.side = side;
  p.group = group;
  p.level = level;
  p.sources.push_back({sided(pattern, side), with, without});
  parts.push_back(std::move(p));
}

const char* kOrdinals[] = {"first",   "second", "third", "fourth", "fifth",    "sixth",
                           "seventh", "eighth", "ninth", "tenth",  "eleventh", "twelfth"};

void add_axial_bones(std::vector<CatalogPart>& parts) {
  add_bone(parts, "Skull", 'M', "head", "skull", "skull_without_mandible");
  add_bone(parts, "Mandible", 'M', "jaw", "skull", "mandible");
  add_bone(parts, "Hyoid", 'M', "neck", "C3", "hyoid_bone");
  add_bone(parts, "Atlas (C1)", 'M', "neck", "C1", "atlas");
  add_bone(parts, "Axis (C2)", 'M', "neck", "C2", "axis");
  for (int i = 3; i <= 7; ++i)
    add_bone(parts, numbered("C", i) + " vertebra", 'M', "neck", numbered("C", i),
             std::string(kOrdinals[i - 1]) + "_cervical_vertebra");
  for (int i = 1; i <= 12; ++i)
    add_bone(parts, numbered("T", i) + " vertebra", 'M', "thorax", numbered("T", i),
             std::string(kOrdinals[i - 1]) + "_thoracic_vertebra");
  for (int i = 1; i <= 5; ++i)
    add_bone(parts, numbered("L", i) + " vertebra", 'M', "lumbar", numbered("L", i),
             std::string(kOrdinals[i - 1]) + "_lumbar_vertebra");
  add_bone(parts, "Sacrum", 'M', "pelvis", "S1", "sacrum");
  add_bone(parts, "Sternum", 'M', "thorax", "T4", "sternum");
  for (char side : {'R', 'L'}) {
    add_bone(parts, "hip bone", side, "pelvis", "S1", "{side}_hip_bone");
    for (int i = 1; i <= 12; ++i)
      add_bone(parts, std::string(kOrdinals[i - 1]) + " rib", side, "thorax", numbered("T", i),
               "{side}_" + std::string(kOrdinals[i - 1]) + "_rib");
    add_bone(parts, "costal cartilages", side, "thorax", "T4", "{side}_costal_cartilages_1-7");
  }
}

void add_limb_bones(std::vector<CatalogPart>& parts) {
  for (char side : {'R', 'L'}) {
    add_bone(parts, "clavicle", side, "clavicle", "", "{side}_clavicle");
    add_bone(parts, "scapula", side, "scapula", "", "{side}_scapula");
    add_bone(parts, "humerus", side, "humerus", "", "{side}_humerus");
    add_bone(parts, "radius", side, "forearm", "", "{side}_radius");
    add_bone(parts, "ulna", side, "forearm", "", "{side}_ulna");
    add_bone(parts, "hand", side, "hand", "", "bones_of_{side}_hand", "", "phalanx");
    add_bone(parts, "fingers", side, "fingers", "", "bones_of_{side}_hand", "phalanx", "");
    add_bone(parts, "femur", side, "femur", "", "{side}_femur");
    add_bone(parts, "patella", side, "patella", "", "{side}_patella");
    add_bone(parts, "tibia", side, "shank", "", "{side}_tibia");
    add_bone(parts, "fibula", side, "shank", "", "{side}_fibula");
    add_bone(parts, "foot", side, "foot", "", "bones_of_{side}_foot", "", "phalanx");
    add_bone(parts, "toes", side, "toes", "", "bones_of_{side}_foot", "phalanx", "");
  }
}

}  // namespace

std::string snake_case(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      s += char(std::tolower(static_cast<unsigned char>(c)));
    else if (!s.empty() && s.back() != '_')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

std::string CatalogPart::file() const {
  return std::string(kind == PartKind::Bone ? "bones/" : "muscles/") + snake_case(name) + ".obj";
}

const std::vector<MuscleGroup>& muscle_groups() {
  static const std::vector<MuscleGroup> groups = {
      {"deltoid", "deltoid", {"deltoid"}},
      {"trapezius", "trapezius", {"trapezius"}},
      {"pectoralis_major", "pectoralis major", {"pectoralis_major"}},
      {"latissimus_dorsi", "latissimus dorsi", {"latissimus_dorsi"}},
      {"biceps_brachii", "biceps brachii", {"biceps_brachii"}},
      {"triceps_brachii", "triceps brachii", {"triceps_brachii"}},
      {"brachialis", "brachialis", {"brachialis", "coracobrachialis"}},
      {"rotator_cuff",
       "rotator cuff",
       {"supraspinatus", "infraspinatus_muscle", "teres_minor", "subscapularis", "teres_major"}},
      {"serratus_anterior", "serratus anterior", {"serratus_anterior", "pectoralis_minor"}},
      {"rhomboids", "rhomboids and levator scapulae", {"rhomboid_major", "rhomboid_minor", "levator_scapulae"}},
      {"forearm_flexors",
       "forearm flexors",
       {"flexor_carpi_radialis", "humeral_head_of_{side}_flexor_carpi_ulnaris",
        "ulnar_head_of_{side}_flexor_carpi_ulnaris", "humeral_head_of_{side}_pronator_teres",
        "ulnar_head_of_{side}_pronator_teres", "flexor_digitorum_superficialis", "flexor_digitorum_profundus"}},
      {"forearm_extensors",
       "forearm extensors",
       {"brachioradialis", "extensor_carpi_radialis_longus", "extensor_carpi_radialis_brevis", "extensor_digitorum",
        "extensor_carpi_ulnaris"}},
      {"sternocleidomastoid", "sternocleidomastoid", {"sternocleidomastoid"}},
      {"splenius_capitis", "splenius capitis", {"splenius_capitis"}},
      {"erector_spinae", "erector spinae", {"iliocostalis", "longissimus", "spinalis_thoracis"}},
      {"rectus_abdominis", "rectus abdominis", {"rectus_abdominis"}},
      {"external_oblique", "external oblique", {"external_oblique"}},
      {"gluteus_maximus", "gluteus maximus", {"gluteus_maximus"}},
      {"gluteus_medius",
       "gluteus medius and minimus",
       {"gluteus_medius", "gluteus_minimus", "tensor_fasciae_latae", "piriformis"}},
      {"iliopsoas", "iliopsoas", {"iliacus", "psoas_major"}},
      {"quadriceps", "quadriceps", {"rectus_femoris", "vastus_lateralis", "vastus_medialis", "vastus_intermedius"}},
      {"hamstrings", "hamstrings", {"biceps_femoris", "semitendinosus", "semimembranosus"}},
      {"adductors",
       "adductors",
       {"adductor_longus", "adductor_brevis", "adductor_magnus", "adductor_minimus", "pectineus", "gracilis"}},
      {"sartorius", "sartorius", {"sartorius"}},
      {"gastrocnemius", "gastrocnemius", {"gastrocnemius"}},
      {"soleus", "soleus", {"soleus"}},
      {"anterior_leg", "anterior leg muscles", {"tibialis_anterior", "extensor_digitorum_longus"}},
      {"fibularis", "fibularis", {"fibularis_longus", "fibularis_brevis"}},
      {"deep_posterior_leg",
       "deep posterior leg muscles",
       {"tibialis_posterior", "flexor_digitorum_longus", "flexor_hallucis_longus"}},
  };
  return groups;
}

const std::vector<CatalogPart>& template_catalog() {
  static const std::vector<CatalogPart> parts = [] {
    std::vector<CatalogPart> p;
    add_axial_bones(p);
    add_limb_bones(p);
    for (char side : {'R', 'L'})
      for (const MuscleGroup& g : muscle_groups()) {
        CatalogPart m;
        m.name = side_word(side) + g.title;
        m.kind = PartKind::Muscle;
        m.side = side;
        m.group = g.group;
        for (const std::string& stem : g.muscles) {
          std::string pattern = stem;
          if (pattern.find("{side}") == std::string::npos) pattern.insert(0, "{side}_");
          m.sources.push_back({sided(pattern, side), "", ""});
        }
        p.push_back(std::move(m));
      }
    return p;
  }();
  return parts;
}

const std::vector<std::string>& spine_levels() {
  static const std::vector<std::string> levels = [] {
    std::vector<std::string> l = {"skull"};
    for (int i = 1; i <= 7; ++i) l.push_back(numbered("C", i));
    for (int i = 1; i <= 12; ++i) l.push_back(numbered("T", i));
    for (int i = 1; i <= 5; ++i) l.push_back(numbered("L", i));
    l.push_back("S1");
    return l;
  }();
  return levels;
}

int spine_level_index(const std::string& level) {
  const auto& l = spine_levels();
  const auto it = std::find(l.begin(), l.end(), level);
  return it == l.end() ? -1 : int(it - l.begin());
}

}  // namespace aiw
