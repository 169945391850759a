#include "rig/joint_map.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "rig/bones.hpp"

namespace aiw {
namespace {

struct Entry {
  const char* pattern;  // glob; {S} and {s} stand for the preset's two side-token sets
  const char* role;     // without side suffix; sided when the pattern has {S} or {s}
};

struct Preset {
  const char* name;
  const char* S[2];  // {S} for right, left
  const char* s[2];  // {s} for right, left
  std::vector<Entry> entries;
};

const char* kFingerWords[] = {"Thumb", "Index", "Middle", "Ring", "Pinky", "Little"};

const std::vector<Preset>& presets() {
  // One preset per block, its name patterns packed as a table (kept so by hand):
  // clang-format off
  static const std::vector<Preset> p = {
      {"mixamo", {"Right", "Left"}, {"Right", "Left"},
       {{"Hips", "hips"}, {"Spine", "spine"}, {"Spine1", "spine"}, {"Spine2", "spine"}, {"Spine3", "spine"},
        {"Neck", "neck"}, {"Neck1", "neck"}, {"Head", "head"}, {"HeadTop_End", "head_end"}, {"Jaw", "jaw"},
        {"{S}Shoulder", "clavicle"}, {"{S}Arm", "upper_arm"}, {"{S}ForeArm", "forearm"}, {"{S}Hand", "hand"},
        {"{S}Hand?*", "fingers"}, {"{S}UpLeg", "thigh"}, {"{S}Leg", "shank"}, {"{S}Foot", "foot"},
        {"{S}ToeBase", "toes"}, {"{S}Toe_End", "toe_end"}}},
      {"unreal", {"r", "l"}, {"r", "l"},
       {{"pelvis", "hips"}, {"spine_0?", "spine"}, {"neck_0?", "neck"}, {"head", "head"},
        {"clavicle_{s}", "clavicle"}, {"upperarm_{s}", "upper_arm"}, {"lowerarm_{s}", "forearm"}, {"hand_{s}", "hand"},
        {"thumb_0?_{s}", "fingers"}, {"index_0?_{s}", "fingers"}, {"middle_0?_{s}", "fingers"},
        {"ring_0?_{s}", "fingers"}, {"pinky_0?_{s}", "fingers"}, {"thigh_{s}", "thigh"}, {"calf_{s}", "shank"},
        {"foot_{s}", "foot"}, {"ball_{s}", "toes"}}},
      {"unity", {"Right", "Left"}, {"R", "L"},
       {{"Hips", "hips"}, {"Spine", "spine"}, {"Chest", "spine"}, {"UpperChest", "spine"}, {"Neck", "neck"},
        {"Head", "head"}, {"Jaw", "jaw"}, {"{S}Shoulder", "clavicle"}, {"{S}UpperArm", "upper_arm"},
        {"{S}LowerArm", "forearm"}, {"{S}Hand", "hand"}, {"{S}Thumb*", "fingers"}, {"{S}Index*", "fingers"},
        {"{S}Middle*", "fingers"}, {"{S}Ring*", "fingers"}, {"{S}Little*", "fingers"}, {"{S}UpperLeg", "thigh"},
        {"{S}LowerLeg", "shank"}, {"{S}Foot", "foot"}, {"{S}Toes", "toes"},
        {"J_Bip_C_Hips", "hips"}, {"J_Bip_C_Spine", "spine"}, {"J_Bip_C_Chest", "spine"},
        {"J_Bip_C_UpperChest", "spine"}, {"J_Bip_C_Neck", "neck"}, {"J_Bip_C_Head", "head"},
        {"J_Bip_{s}_Shoulder", "clavicle"}, {"J_Bip_{s}_UpperArm", "upper_arm"}, {"J_Bip_{s}_LowerArm", "forearm"},
        {"J_Bip_{s}_Hand", "hand"}, {"J_Bip_{s}_Thumb*", "fingers"}, {"J_Bip_{s}_Index*", "fingers"},
        {"J_Bip_{s}_Middle*", "fingers"}, {"J_Bip_{s}_Ring*", "fingers"}, {"J_Bip_{s}_Little*", "fingers"},
        {"J_Bip_{s}_UpperLeg", "thigh"}, {"J_Bip_{s}_LowerLeg", "shank"}, {"J_Bip_{s}_Foot", "foot"},
        {"J_Bip_{s}_ToeBase", "toes"}}},
      {"rigify", {"R", "L"}, {"R", "L"},
       {{"DEF-spine", "hips"}, {"DEF-spine.001", "spine"}, {"DEF-spine.002", "spine"},
        {"DEF-spine.003", "spine"}, {"DEF-spine.004", "neck"}, {"DEF-spine.005", "neck"}, {"DEF-spine.006", "head"},
        {"DEF-jaw", "jaw"}, {"DEF-shoulder.{S}", "clavicle"}, {"DEF-upper_arm.{S}", "upper_arm"},
        {"DEF-forearm.{S}", "forearm"}, {"DEF-hand.{S}", "hand"}, {"DEF-f_*.{S}", "fingers"},
        {"DEF-thumb.*.{S}", "fingers"}, {"DEF-palm.*.{S}", "fingers"}, {"DEF-thigh.{S}", "thigh"},
        {"DEF-shin.{S}", "shank"}, {"DEF-foot.{S}", "foot"}, {"DEF-toe.{S}", "toes"}}},
      {"quaternius", {"R", "L"}, {"R", "L"},
       {{"Hips", "hips"}, {"Abdomen", "spine"}, {"Torso", "spine"}, {"Chest", "spine"}, {"Neck", "neck"},
        {"Head", "head"}, {"Shoulder.{S}", "clavicle"}, {"UpperArm.{S}", "upper_arm"}, {"LowerArm.{S}", "forearm"},
        {"Hand.{S}", "hand"}, {"Index*.{S}", "fingers"}, {"Middle*.{S}", "fingers"}, {"Ring*.{S}", "fingers"},
        {"Pinky*.{S}", "fingers"}, {"Thumb*.{S}", "fingers"}, {"Palm*.{S}", "fingers"}, {"UpperLeg.{S}", "thigh"},
        {"LowerLeg.{S}", "shank"}, {"Foot.{S}", "foot"}, {"Toes.{S}", "toes"}, {"Toe.{S}", "toes"}}},
  };
  // clang-format on
  return p;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

bool has_glob(const std::string& p) { return p.find_first_of("*?") != std::string::npos; }

// The role of one joint name under a preset ("" when none). Exact patterns win over globs.
std::string preset_role(const Preset& p, const std::string& name) {
  for (int pass = 0; pass < 2; ++pass)
    for (const Entry& e : p.entries) {
      const std::string pat = e.pattern;
      if (has_glob(pat) != (pass == 1)) continue;
      const bool sided = pat.find("{S}") != std::string::npos || pat.find("{s}") != std::string::npos;
      for (int side = 0; side < (sided ? 2 : 1); ++side) {
        const std::string concrete = replace_all(replace_all(pat, "{S}", p.S[side]), "{s}", p.s[side]);
        if (glob_match(concrete, name)) return std::string(e.role) + (sided ? (side == 0 ? "_r" : "_l") : "");
      }
    }
  return "";
}

// Generic and anatomical names: a side token and a body word.
struct Split {
  std::string base;
  int side = -1;  // 0 right, 1 left, -1 none
};
Split split_side(const std::string& lname) {
  static const char* suffixes[][2] = {{".r", ".l"}, {"_r", "_l"}, {"-r", "-l"}, {" r", " l"}, {"right", "left"}};
  static const char* prefixes[][2] = {{"right", "left"}, {"r_", "l_"}, {"r.", "l."}, {"r-", "l-"}};
  for (const auto& sfx : suffixes)
    for (int s = 0; s < 2; ++s) {
      const std::string t = sfx[s];
      if (lname.size() > t.size() && lname.compare(lname.size() - t.size(), t.size(), t) == 0)
        return {lname.substr(0, lname.size() - t.size()), s};
    }
  for (const auto& pre : prefixes)
    for (int s = 0; s < 2; ++s) {
      const std::string t = pre[s];
      if (lname.size() > t.size() && lname.compare(0, t.size(), t) == 0) return {lname.substr(t.size()), s};
    }
  return {lname, -1};
}

std::string body_word_role(std::string base, bool anatomical) {
  base = replace_all(replace_all(replace_all(base, "_", ""), "-", ""), " ", "");
  while (!base.empty() && std::isdigit(static_cast<unsigned char>(base.back()))) base.pop_back();
  if (anatomical) {
    static const std::map<std::string, std::string> a = {
        {"thorax", "spine_t12"}, {"thoraxend", "spine_t1"}, {"pelvis", "hips"},     {"clavicle", "clavicle"},
        {"scapula", "scapula"},  {"humerus", "upper_arm"},  {"forearm", "forearm"}, {"forearmend", "wrist_end"},
        {"hand", "hand"},        {"femur", "thigh"},        {"tibia", "shank"},     {"foot", "foot"},
        {"skull", "head"},       {"cervical", "neck"}};
    const auto it = a.find(base);
    return it == a.end() ? "" : it->second;
  }
  static const std::map<std::string, std::string> g = {
      {"hips", "hips"},         {"hip", "hips"},         {"pelvis", "hips"},
      {"spine", "spine"},       {"abdomen", "spine"},    {"torso", "spine"},
      {"chest", "spine"},       {"upperchest", "spine"}, {"neck", "neck"},
      {"head", "head"},         {"jaw", "jaw"},          {"shoulder", "clavicle"},
      {"clavicle", "clavicle"}, {"collar", "clavicle"},  {"upperarm", "upper_arm"},
      {"uparm", "upper_arm"},   {"arm", "upper_arm"},    {"forearm", "forearm"},
      {"lowerarm", "forearm"},  {"elbow", "forearm"},    {"hand", "hand"},
      {"wrist", "hand"},        {"thigh", "thigh"},      {"upperleg", "thigh"},
      {"upleg", "thigh"},       {"shin", "shank"},       {"calf", "shank"},
      {"lowerleg", "shank"},    {"knee", "shank"},       {"foot", "foot"},
      {"ankle", "foot"},        {"toe", "toes"},         {"toes", "toes"},
      {"toebase", "toes"},      {"ball", "toes"}};
  const auto it = g.find(base);
  if (it != g.end()) return it->second;
  for (const char* f : kFingerWords)
    if (base.rfind(lower(f), 0) == 0) return "fingers";
  return "";
}

std::string word_role(const std::string& name, bool anatomical) {
  const Split sp = split_side(lower(name));
  std::string role = body_word_role(sp.base, anatomical);
  static const std::vector<std::string> unsided = {"hips", "spine", "neck", "head", "jaw", "spine_t12", "spine_t1"};
  const bool needs_side = !role.empty() && std::find(unsided.begin(), unsided.end(), role) == unsided.end();
  if (!needs_side) return sp.side < 0 ? role : "";
  if (sp.side < 0) return anatomical ? role + "_?" : "";  // side from the geometry (humanoid.hpp)
  return role + (sp.side == 0 ? "_r" : "_l");
}

int depth_of(const Skin& skin, int j) {
  int d = 0;
  for (int p = skin.joints[size_t(j)].parent; p >= 0; p = skin.joints[size_t(p)].parent) ++d;
  return d;
}

// Single roles keep their first (shallowest) joint; the rest of a doubly matched single role are dropped.
RoleMap collect(const Skin& skin, const std::vector<std::string>& role_of_joint) {
  RoleMap m;
  std::vector<int> order(skin.joints.size());
  for (size_t j = 0; j < order.size(); ++j) order[j] = int(j);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth_of(skin, a) < depth_of(skin, b); });
  for (int j : order) {
    const std::string& r = role_of_joint[size_t(j)];
    if (r.empty()) continue;
    auto& v = m[r];
    if (v.empty() || role_is_multi(r) || r.back() == '?') v.push_back(j);
  }
  return m;
}

}  // namespace

std::string strip_namespace(const std::string& name) {
  const size_t at = name.find_last_of(":|");
  return at == std::string::npos ? name : name.substr(at + 1);
}

const std::vector<std::string>& rig_roles() {
  static const std::vector<std::string> roles = [] {
    std::vector<std::string> r = {"hips", "spine", "spine_t12", "spine_t1", "neck", "head", "head_end", "jaw"};
    for (const char* base : {"clavicle", "scapula", "upper_arm", "forearm", "hand", "fingers", "hand_end", "wrist_end",
                             "thigh", "shank", "foot", "toes", "toe_end"})
      for (const char* side : {"_r", "_l"}) r.push_back(std::string(base) + side);
    return r;
  }();
  return roles;
}

bool role_is_multi(const std::string& role) {
  return role == "spine" || role == "neck" || role == "fingers_r" || role == "fingers_l";
}

const std::vector<std::string>& rig_preset_names() {
  static const std::vector<std::string> names = {"mixamo", "unreal",     "unity",      "vrm",
                                                 "rigify", "quaternius", "anatomical", "generic"};
  return names;
}

RoleMap match_preset(const Skin& skin, const std::string& preset) {
  const std::string p = lower(preset) == "vrm" ? "unity" : lower(preset);
  std::vector<std::string> role(skin.joints.size());
  const Preset* named = nullptr;
  for (const Preset& pr : presets())
    if (p == pr.name) named = &pr;
  if (!named && p != "anatomical" && p != "generic") {
    std::string list;
    for (const auto& n : rig_preset_names()) list += (list.empty() ? "" : ", ") + n;
    fail(ErrorKind::Usage, "--rig " + preset + ": unknown preset; use auto or one of " + list);
  }
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const std::string name = strip_namespace(skin.joints[j].name);
    role[j] = named ? preset_role(*named, name) : word_role(name, p == "anatomical");
  }
  return collect(skin, role);
}

std::pair<std::string, RoleMap> best_preset(const Skin& skin) {
  std::pair<std::string, RoleMap> best;
  size_t best_count = 0;
  for (const std::string& name : rig_preset_names()) {
    if (name == "vrm") continue;
    RoleMap m = match_preset(skin, name);
    size_t count = 0;
    for (const auto& [r, js] : m) count += js.size();
    if (count > best_count) best_count = count, best = {name, std::move(m)};
  }
  return best;
}

void apply_map_file(const Skin& skin, const std::string& path, RoleMap& roles) {
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Input, path + ": cannot read the joint map");
  std::ostringstream text;
  text << in.rdbuf();
  apply_joint_map(skin, text.str(), path, roles);
}

void apply_joint_map(const Skin& skin, const std::string& text, const std::string& path, RoleMap& roles) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, nullptr, true, true);
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("aiw_joint_map", 0) != 1 || !j.contains("joints") || !j["joints"].is_object())
    fail(ErrorKind::Input,
         path + ": a joint map is {\"aiw_joint_map\": 1, \"joints\": {\"<role>\": \"<joint>\", ...}}");
  const auto& known = rig_roles();
  auto find_joint = [&](const std::string& name, const std::string& role) {
    for (size_t k = 0; k < skin.joints.size(); ++k)
      if (skin.joints[k].name == name) return int(k);
    std::string similar;
    for (const auto& sj : skin.joints)
      if (lower(sj.name).find(lower(strip_namespace(name))) != std::string::npos ||
          lower(name).find(lower(sj.name)) != std::string::npos)
        similar += (similar.empty() ? "" : ", ") + sj.name;
    fail(ErrorKind::Input, path + ": joints." + role + ": '" + name + "' is not a joint of the skin" +
                               (similar.empty() ? "" : "; similar joints: " + similar) + " (names are case-sensitive)");
  };
  for (const auto& [role, value] : j["joints"].items()) {
    if (role.rfind("_", 0) == 0) continue;
    if (std::find(known.begin(), known.end(), role) == known.end())
      fail(ErrorKind::Input, path + ": joints: unknown role '" + role +
                                 "'; roles are hips, spine, neck, head, "
                                 "clavicle_r, upper_arm_r, forearm_r, hand_r, thigh_r, shank_r, foot_r, toes_r, ... "
                                 "(docs/anatomy-fit.md)");
    std::vector<int> js;
    if (value.is_string())
      js.push_back(find_joint(value.get<std::string>(), role));
    else if (value.is_array() && role_is_multi(role))
      for (const auto& v : value) js.push_back(find_joint(v.is_string() ? v.get<std::string>() : v.dump(), role));
    else
      fail(ErrorKind::Input,
           path + ": joints." + role + ": give a joint name" + (role_is_multi(role) ? " or a list of names" : ""));
    for (auto& [r, v] : roles)
      v.erase(std::remove_if(v.begin(), v.end(), [&](int x) { return std::count(js.begin(), js.end(), x) > 0; }),
              v.end());
    roles[role] = js;
  }
  for (auto it = roles.begin(); it != roles.end();) it = it->second.empty() ? roles.erase(it) : std::next(it);
}

}  // namespace aiw
