// The hierarchy fallback of humanoid.hpp: roles from the skeleton's shape when no name preset matches.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

#include "rig/humanoid.hpp"

namespace aiw {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// End markers and IK targets never form limbs (the same name rules as rig/bones.hpp).
bool is_marker(const std::string& name) {
  const std::string n = lower(name);
  return n.find("pole") != std::string::npos || n.find("target") != std::string::npos ||
         (n.size() >= 3 && n.compare(n.size() - 3, 3, "end") == 0);
}

struct Tree {
  const std::vector<glm::dvec3>& pos;
  std::vector<std::vector<int>> children;
  std::vector<int> size;  // joints in the subtree
  std::vector<bool> marker;

  Tree(const Skin& skin, const std::vector<glm::dvec3>& p)
      : pos(p), children(p.size()), size(p.size(), 1), marker(p.size()) {
    for (size_t j = 0; j < p.size(); ++j) {
      marker[j] = is_marker(skin.joints[j].name);
      if (skin.joints[j].parent >= 0 && !marker[j]) children[size_t(skin.joints[j].parent)].push_back(int(j));
    }
    std::function<int(int)> count = [&](int j) {
      for (int c : children[size_t(j)]) size[size_t(j)] += count(c);
      return size[size_t(j)];
    };
    for (size_t j = 0; j < p.size(); ++j)
      if (skin.joints[j].parent < 0) count(int(j));
  }
  // The main chain from j: each time the child with the largest subtree (ties: the farthest).
  std::vector<int> chain(int j) const {
    std::vector<int> c = {j};
    while (!children[size_t(c.back())].empty()) {
      const auto& ch = children[size_t(c.back())];
      const int from = c.back();
      c.push_back(*std::max_element(ch.begin(), ch.end(), [&](int a, int b) {
        if (size[size_t(a)] != size[size_t(b)]) return size[size_t(a)] < size[size_t(b)];
        return glm::length(pos[size_t(a)] - pos[size_t(from)]) < glm::length(pos[size_t(b)] - pos[size_t(from)]);
      }));
    }
    return c;
  }
  double length(const std::vector<int>& c) const {
    double l = 0;
    for (size_t i = 1; i < c.size(); ++i) l += glm::length(pos[size_t(c[i])] - pos[size_t(c[i - 1])]);
    return l;
  }
  bool is_ancestor(int a, int d, const Skin& skin) const {
    for (int p = skin.joints[size_t(d)].parent; p >= 0; p = skin.joints[size_t(p)].parent)
      if (p == a) return true;
    return false;
  }
};

struct LimbPair {
  int at = -1;            // the joint both hang from
  std::vector<int> a, b;  // their main chains
  double length = 0;
};

bool mirrored(const Tree& t, const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size() || a.size() < 3) return false;
  const glm::dvec3 pa = t.pos[size_t(a[0])], pb = t.pos[size_t(b[0])];
  if (glm::length(pa - pb) <= 0) return false;
  const glm::dvec3 n = glm::normalize(pa - pb), m = 0.5 * (pa + pb);
  const double tol = 0.15 * std::max(t.length(a), t.length(b));
  for (size_t i = 0; i < a.size(); ++i) {
    const glm::dvec3 q = t.pos[size_t(b[i])];
    const glm::dvec3 r = q - 2.0 * glm::dot(q - m, n) * n;
    if (glm::length(r - t.pos[size_t(a[i])]) > tol) return false;
  }
  return true;
}

std::vector<LimbPair> limb_pairs(const Tree& t, double min_length) {
  std::vector<LimbPair> out;
  for (size_t j = 0; j < t.children.size(); ++j) {
    const auto& ch = t.children[j];
    for (size_t x = 0; x < ch.size(); ++x)
      for (size_t y = x + 1; y < ch.size(); ++y) {
        LimbPair p{int(j), t.chain(ch[x]), t.chain(ch[y]), 0};
        p.length = 0.5 * (t.length(p.a) + t.length(p.b));
        if (p.length >= min_length && mirrored(t, p.a, p.b)) out.push_back(std::move(p));
      }
  }
  return out;
}

// The first joint of a limb chain whose segment is at least 25% of the chain: the long bones start there.
size_t first_long(const Tree& t, const std::vector<int>& c) {
  const double total = t.length(c);
  for (size_t i = 0; i + 1 < c.size(); ++i)
    if (glm::length(t.pos[size_t(c[i + 1])] - t.pos[size_t(c[i])]) >= 0.25 * total) return i;
  return 0;
}

// Provisional side of a chain from its joint names (0 right, 1 left, -1 unknown).
int name_side(const Skin& skin, const std::vector<int>& c) {
  int votes[2] = {0, 0};
  for (int j : c) {
    const std::string n = strip_namespace(skin.joints[size_t(j)].name);
    const std::string l = lower(n);
    for (const char* tok : {"right", "_r", ".r", "r_", "_r_"})
      if (l.find(tok) != std::string::npos) ++votes[0];
    for (const char* tok : {"left", "_l", ".l", "l_", "_l_"})
      if (l.find(tok) != std::string::npos) ++votes[1];
  }
  return votes[0] > votes[1] ? 0 : votes[1] > votes[0] ? 1 : -1;
}

void assign_leg(const Tree& t, const std::vector<int>& c, const std::string& s, RoleMap& roles) {
  const char* names[] = {"thigh", "shank", "foot", "toes", "toe_end"};
  size_t k = 0;
  for (size_t i = first_long(t, c); i < c.size() && k < 5; ++i, ++k) roles[std::string(names[k]) + s] = {c[i]};
}

void assign_arm(const Tree& t, const std::vector<int>& c, const std::string& s, RoleMap& roles) {
  const size_t ua = first_long(t, c);
  if (ua > 0) roles["clavicle" + s] = {c[ua - 1]};
  const char* names[] = {"upper_arm", "forearm", "hand"};
  for (size_t k = 0; k < 3 && ua + k < c.size(); ++k) roles[std::string(names[k]) + s] = {c[ua + k]};
  if (ua + 2 >= c.size()) return;
  std::function<void(int)> fingers = [&](int j) {
    for (int ch : t.children[size_t(j)]) roles["fingers" + s].push_back(ch), fingers(ch);
  };
  fingers(c[ua + 2]);
}

}  // namespace

RoleMap hierarchy_roles(const Skin& skin, const std::vector<glm::dvec3>& pos, std::string& why) {
  const Tree t(skin, pos);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (size_t j = 0; j < pos.size(); ++j)
    if (!t.marker[j]) lo = glm::min(lo, pos[j]), hi = glm::max(hi, pos[j]);
  const std::vector<LimbPair> pairs = limb_pairs(t, 0.2 * glm::length(hi - lo));
  const LimbPair *legs = nullptr, *arms = nullptr;
  for (const auto& p : pairs)
    for (const auto& q : pairs)
      if (t.is_ancestor(p.at, q.at, skin) && (!legs || p.length + q.length > legs->length + arms->length))
        legs = &p, arms = &q;
  if (!legs) {
    why = std::to_string(pairs.size()) +
          " mirrored limb pair(s) found, but no leg pair at a joint with an arm pair below it";
    return {};
  }
  RoleMap roles;
  roles["hips"] = {legs->at};
  std::vector<int> spine;
  for (int j = arms->at; j != legs->at; j = skin.joints[size_t(j)].parent) spine.insert(spine.begin(), j);
  roles["spine"] = spine;
  // The neck and head: the arms' joint's other child with the longest chain.
  std::vector<int> neck;
  for (int c : t.children[size_t(arms->at)])
    if (c != arms->a[0] && c != arms->b[0] && t.length(t.chain(c)) >= t.length(neck)) neck = t.chain(c);
  // One joint: the head. More: the first is the neck, the second the head (what follows it are eyes, jaw
  // or tips, which keep their own segments).
  if (neck.size() == 1)
    roles["head"] = {neck[0]};
  else if (neck.size() >= 2)
    roles["neck"] = {neck[0]}, roles["head"] = {neck[1]};
  const bool swap = name_side(skin, legs->a) == 1 || name_side(skin, arms->a) == 1;
  assign_leg(t, legs->a, swap ? "_l" : "_r", roles);
  assign_leg(t, legs->b, swap ? "_r" : "_l", roles);
  const bool swap_arms = name_side(skin, arms->a) >= 0 ? name_side(skin, arms->a) == 1 : swap;
  assign_arm(t, arms->a, swap_arms ? "_l" : "_r", roles);
  assign_arm(t, arms->b, swap_arms ? "_r" : "_l", roles);
  return roles;
}

}  // namespace aiw
