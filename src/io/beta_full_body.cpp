#include "io/beta_full_body.hpp"

#include <algorithm>
#include <cctype>

namespace aiw {
namespace {

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = char(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

}  // namespace

const std::vector<std::string>& full_body_bones() {
  static const std::vector<std::string> b = {
      "head",    "jaw",     "neck", "thorax",  "lumbar spine", "pelvis",  "clavicle", "scapula", "shoulder girdle",
      "humerus", "forearm", "hand", "fingers", "femur",        "patella", "shank",    "foot",    "toes"};
  return b;
}

bool full_body_bone_is_midline(const std::string& t) {
  return t == "head" || t == "jaw" || t == "neck" || t == "thorax" || t == "lumbar spine" || t == "pelvis";
}

const std::vector<FullBodyRow>& full_body_rows() {
  const std::map<std::string, double> girdle = {{"clavicle", 1}, {"scapula", 1}, {"shoulder girdle", 1}};
  const std::map<std::string, double> arm_muscle = {
      {"clavicle", 1}, {"scapula", 1}, {"shoulder girdle", 1}, {"forearm", 1}};
  const std::map<std::string, double> trunk_arm = {{"scapula", 1}, {"shoulder girdle", 1}, {"humerus", 1}};
  const std::map<std::string, double> thigh = {{"pelvis", 1}, {"lumbar spine", 1}, {"shank", 1}, {"patella", 1}};
  const std::map<std::string, double> calf = {{"femur", 1}, {"foot", 1}, {"toes", 1}};
  const std::map<std::string, double> glute = {{"lumbar spine", 1}, {"thorax", 1}, {"shank", 1}};
  const std::map<std::string, double> neck = {{"thorax", 1}, {"clavicle", 1}, {"scapula", 1}, {"shoulder girdle", 1}};
  const char* elbow =
      "the upper arm's muscles belong to the humerus: the girdle's weight stays above them (Table 1) and the "
      "forearm's below the elbow";
  // One row per muscle, as in the table of docs/anatomy-fit.md (kept so by hand):
  // clang-format off
  static const std::vector<FullBodyRow> rows = {
      {"deltoid", girdle, "Table 1", "the three deltoid heads of Table 1 (one mesh here): the shoulder cap follows the humerus"},
      {"trapezius", [&] { auto m = trunk_arm; m["head"] = 1; return m; }(), "Table 1 + this project",
       "Table 1; and the head's weight does not run down the trapezius onto the shoulders"},
      {"pectoralis major", trunk_arm, "Table 1", "the chest does not follow the raised arm (the clavicle may pass: its head attaches there)"},
      {"latissimus dorsi", trunk_arm, "Table 1", "the back and the side of the chest do not follow the arm"},
      {"biceps brachii", arm_muscle, "Table 1 + this project", elbow},
      {"triceps brachii", arm_muscle, "Table 1 + this project", elbow},
      {"brachialis", arm_muscle, "Table 1 + this project", elbow},
      {"rotator cuff", {{"humerus", 1}}, "this project",
       "the cuff lies on the scapula: the skin over the shoulder blade follows the scapula, not the arm (the seed's Figure 3)"},
      {"serratus anterior", {{"humerus", 1}}, "this project", "the side of the chest stays with the thorax when the arm rises"},
      {"rhomboids and levator scapulae", {{"humerus", 1}, {"head", 1}}, "this project",
       "between the scapula and the spine: neither the arm's nor the head's weight reaches the upper back"},
      {"forearm flexors", {{"humerus", 1}, {"hand", 1}, {"fingers", 1}}, "this project",
       "elbow and wrist: the forearm's skin stays on the forearm"},
      {"forearm extensors", {{"humerus", 1}, {"hand", 1}, {"fingers", 1}}, "this project",
       "elbow and wrist: the forearm's skin stays on the forearm"},
      {"sternocleidomastoid", neck, "this project", "neck: the chest's and the shoulders' weight stops at the neck's muscles"},
      {"splenius capitis", neck, "this project", "neck: the chest's and the shoulders' weight stops at the neck's muscles"},
      {"erector spinae", {{"scapula", 1}, {"shoulder girdle", 1}, {"humerus", 1}, {"femur", 1}, {"head", 1}}, "this project",
       "the back's midline follows the spine, not the shoulder blades, the arms, the thighs or the head"},
      {"rectus abdominis", {{"femur", 1}, {"humerus", 1}}, "this project", "trunk: the thigh's weight stops at the groin"},
      {"external oblique", {{"femur", 1}, {"humerus", 1}}, "this project",
       "trunk: the thigh's weight stops at the groin, the arm's at the side of the trunk"},
      {"gluteus maximus", glute, "this project", "hip: the buttock belongs to the pelvis and the thigh, not to the lower back"},
      {"gluteus medius and minimus", glute, "this project", "hip: the side of the hip belongs to the pelvis and the thigh"},
      {"iliopsoas", {}, "this project", "deep, under other muscles: it changes no distance"},
      {"quadriceps", thigh, "this project",
       "thigh: the pelvis's weight stays above the thigh's muscles (as the girdle's above the arm's in Table 1), the shank's below the knee"},
      {"hamstrings", thigh, "this project", "thigh: as the quadriceps, behind"},
      {"adductors", thigh, "this project", "thigh: as the quadriceps, inside"},
      {"sartorius", thigh, "this project", "thigh: as the quadriceps"},
      {"gastrocnemius", calf, "this project", "knee and ankle: the thigh's weight stays above the calf, the foot's below it"},
      {"soleus", calf, "this project", "knee and ankle: as the gastrocnemius"},
      {"anterior leg muscles", calf, "this project", "knee and ankle: the shin follows the shank"},
      {"fibularis", calf, "this project", "knee and ankle: the outside of the calf follows the shank"},
      {"deep posterior leg muscles", calf, "this project", "knee and ankle: as the gastrocnemius"},
  };
  // clang-format on
  return rows;
}

BetaPreset make_full_body_preset() {
  BetaPreset p;
  p.name = "full-body";
  p.description =
      "this project's full-body pass penalties (not the paper's): Table 1 kept for the shoulder and extended to the "
      "neck, trunk, hip, thigh, knee and calf; both sides";
  std::vector<std::pair<std::string, char>> columns;  // (title, side: 'M', 'R', 'L')
  for (const auto& b : full_body_bones()) {
    if (full_body_bone_is_midline(b))
      columns.emplace_back(b, 'M');
    else
      columns.emplace_back(b, 'R'), columns.emplace_back(b, 'L');
  }
  for (const auto& [b, side] : columns)
    p.bones.push_back(side == 'M' ? capitalised(b) : std::string(side == 'R' ? "Right " : "Left ") + b);
  p.beta.assign(p.bones.size(), {});
  for (char side : {'R', 'L'})
    for (const FullBodyRow& r : full_body_rows()) {
      p.muscles.push_back(std::string(side == 'R' ? "Right " : "Left ") + r.muscle);
      for (size_t c = 0; c < columns.size(); ++c) {
        const auto it = r.beta.find(columns[c].first);
        const bool applies = columns[c].second == 'M' || columns[c].second == side;
        p.beta[c].push_back(applies && it != r.beta.end() ? it->second : 0.0);
      }
    }
  return p;
}

}  // namespace aiw
