#include "rig/rig_rules.hpp"

#include "core/error.hpp"

namespace aiw {

const std::vector<std::string>& rig_rule_names() {
  static const std::vector<std::string> names = {"trust-bind-matrices", "tip-nodes", "far-joints",
                                                 "near-joints",         "bone-axis", "axis-children",
                                                 "chain-boundaries",    "end-blends"};
  return names;
}

static bool* rule_flag(RigRules& r, const std::string& name) {
  bool* flags[] = {&r.trust_bind_matrices, &r.tip_nodes,     &r.far_joints,       &r.near_joints,
                   &r.bone_axis,           &r.axis_children, &r.chain_boundaries, &r.end_blends};
  const auto& names = rig_rule_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return flags[i];
  return nullptr;
}

void disable_rig_rules(RigRules& rules, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (name == "all") {
      for (const auto& n : rig_rule_names()) *rule_flag(rules, n) = false;
      continue;
    }
    bool* flag = rule_flag(rules, name);
    if (!flag) {
      std::string list;
      for (const auto& n : rig_rule_names()) list += (list.empty() ? "" : ", ") + n;
      fail(ErrorKind::Usage, "--disable-rules: unknown rule '" + name + "' (rules: " + list + ", or all)");
    }
    *flag = false;
  }
}

}  // namespace aiw
