// Synthetic rigged characters for the rig tests: boxes for body parts, a node tree of joints and helpers, any
// number of skins over it, written as a self-contained .gltf (one data-URI buffer). Joints carry no rotation;
// every skin's inverse bind matrices are the inverse of its joints' world matrices (a consistent bind pose).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace aiw::test {

struct CharacterNode {
  std::string name;
  int parent = -1;     // node index, -1: a scene root
  glm::dvec3 world{};  // world position (no rotation or scale anywhere)
};

struct CharacterPart {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  int skin = 0;
  float stored_weight = 1.0f;  // the single stored weight of every vertex, on the skin's first joint
};

// An axis-aligned box lo..hi with n subdivisions along each axis (closed, outward-facing quads split in two).
inline CharacterPart box_part(const glm::vec3& lo, const glm::vec3& hi, int n, int skin) {
  CharacterPart p;
  p.skin = skin;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = uint32_t(p.positions.size());
      for (int i = 0; i <= n; ++i)
        for (int k = 0; k <= n; ++k) {
          glm::vec3 q;
          q[axis] = side ? hi[axis] : lo[axis];
          q[u] = lo[u] + (hi[u] - lo[u]) * float(i) / float(n);
          q[v] = lo[v] + (hi[v] - lo[v]) * float(k) / float(n);
          p.positions.push_back(q);
        }
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
          const uint32_t a = base + uint32_t(i * (n + 1) + k), b = a + uint32_t(n + 1), c = b + 1, d = a + 1;
          if (side)
            p.indices.insert(p.indices.end(), {a, b, c, a, c, d});
          else
            p.indices.insert(p.indices.end(), {a, c, b, a, d, c});
        }
    }
  return p;
}

// One connected part shaped by cubes: the outer faces of the cells `filled(x, y, z)` of an n.x x n.y x n.z grid
// of cubes of side `cell` from `lo` (faces between a filled and an empty cell, outward, quads split in two;
// corners shared, so the part is one closed surface where its cells touch face to face).
template <class Filled>
CharacterPart cells_part(const glm::vec3& lo, float cell, const glm::ivec3& n, Filled filled, int skin) {
  CharacterPart p;
  p.skin = skin;
  std::map<std::array<int, 3>, uint32_t> corner;
  auto at = [&](glm::ivec3 c) {
    const auto [it, fresh] = corner.try_emplace({c.x, c.y, c.z}, uint32_t(p.positions.size()));
    if (fresh) p.positions.push_back(lo + glm::vec3(c) * cell);
    return it->second;
  };
  auto inside = [&](glm::ivec3 c) {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < n.x && c.y < n.y && c.z < n.z && filled(c.x, c.y, c.z);
  };
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x)
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            const glm::ivec3 c(x, y, z);
            glm::ivec3 out = c;
            out[axis] += side ? 1 : -1;
            if (!inside(c) || inside(out)) continue;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            glm::ivec3 q = c;
            q[axis] += side;
            glm::ivec3 qu = q, quv = q, qv = q;
            qu[u] += 1, quv[u] += 1, quv[v] += 1, qv[v] += 1;
            const uint32_t a = at(q), b = at(qu), cc = at(quv), d = at(qv);
            if (side)
              p.indices.insert(p.indices.end(), {a, b, cc, a, cc, d});
            else
              p.indices.insert(p.indices.end(), {a, cc, b, a, d, cc});
          }
  return p;
}

struct Character {
  std::vector<CharacterNode> nodes;
  std::vector<std::vector<int>> skins;  // per skin: its joint nodes
  std::vector<CharacterPart> parts;     // one mesh (and mesh node) each

  int add(const std::string& name, int parent, const glm::dvec3& world) {
    nodes.push_back({name, parent, world});
    return int(nodes.size()) - 1;
  }

  // The glTF as JSON: nodes (translation relative to the parent), one mesh node per part with its skin, the
  // skins with inverse bind matrices, stored weights (1 on the skin's first joint unless a part says otherwise).
  nlohmann::json gltf() const {
    std::string bin;
    auto put = [&](const void* data, size_t bytes) {
      const size_t at = bin.size();
      bin.append(static_cast<const char*>(data), bytes);
      while (bin.size() % 4) bin.push_back('\0');
      return at;
    };
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["bufferViews"] = nlohmann::json::array();
    j["accessors"] = nlohmann::json::array();
    auto accessor = [&](const void* data, size_t bytes, int component, size_t count, const char* type) {
      j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", put(data, bytes)}, {"byteLength", bytes}});
      j["accessors"].push_back({{"bufferView", j["bufferViews"].size() - 1},
                                {"componentType", component},
                                {"count", count},
                                {"type", type}});
      return int(j["accessors"].size()) - 1;
    };
    nlohmann::json nodes_j = nlohmann::json::array(), roots = nlohmann::json::array();
    for (size_t n = 0; n < nodes.size(); ++n) {
      const glm::dvec3 t =
          nodes[n].world - (nodes[n].parent >= 0 ? nodes[size_t(nodes[n].parent)].world : glm::dvec3(0));
      nodes_j.push_back({{"name", nodes[n].name}, {"translation", {t.x, t.y, t.z}}});
      if (nodes[n].parent >= 0)
        nodes_j[size_t(nodes[n].parent)]["children"].push_back(n);
      else
        roots.push_back(n);
    }
    for (const auto& s : skins) {
      std::vector<float> ibm;
      for (int node : s) {
        const glm::dvec3 w = nodes[size_t(node)].world;
        const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(-w.x), float(-w.y), float(-w.z), 1};
        ibm.insert(ibm.end(), m, m + 16);
      }
      const int acc = accessor(ibm.data(), ibm.size() * 4, 5126, s.size(), "MAT4");
      j["skins"].push_back({{"joints", s}, {"inverseBindMatrices", acc}});
    }
    for (size_t p = 0; p < parts.size(); ++p) {
      const CharacterPart& part = parts[p];
      glm::vec3 lo(1e30f), hi(-1e30f);
      for (const auto& v : part.positions) lo = glm::min(lo, v), hi = glm::max(hi, v);
      const size_t nv = part.positions.size();
      const int pos = accessor(part.positions.data(), nv * 12, 5126, nv, "VEC3");
      j["accessors"][size_t(pos)]["min"] = {lo.x, lo.y, lo.z};
      j["accessors"][size_t(pos)]["max"] = {hi.x, hi.y, hi.z};
      const int idx = accessor(part.indices.data(), part.indices.size() * 4, 5125, part.indices.size(), "SCALAR");
      std::vector<uint8_t> joints(nv * 4, 0);
      std::vector<float> weights(nv * 4, 0.0f);
      for (size_t v = 0; v < nv; ++v) weights[v * 4] = part.stored_weight;
      const int ja = accessor(joints.data(), joints.size(), 5121, nv, "VEC4");
      const int wa = accessor(weights.data(), weights.size() * 4, 5126, nv, "VEC4");
      j["meshes"].push_back(
          {{"primitives",
            {{{"attributes", {{"POSITION", pos}, {"JOINTS_0", ja}, {"WEIGHTS_0", wa}}}, {"indices", idx}}}}});
      nodes_j.push_back({{"name", "part" + std::to_string(p)}, {"mesh", p}, {"skin", part.skin}});
      roots.push_back(nodes_j.size() - 1);
    }
    j["nodes"] = nodes_j;
    j["scenes"] = {{{"nodes", roots}}};
    j["scene"] = 0;
    j["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    return j;
  }

  void write(const fs::path& path) const { write_file(path, gltf().dump()); }

  static std::string base64(const std::string& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
      const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
      out += {t[n >> 18], t[(n >> 12) & 63], t[(n >> 6) & 63], t[n & 63]};
    }
    if (i + 1 == in.size()) {
      const uint32_t n = uint32_t(uint8_t(in[i])) << 16;
      out += {t[n >> 18], t[(n >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
      const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
      out += {t[n >> 18], t[(n >> 12) & 63], t[(n >> 6) & 63], '='};
    }
    return out;
  }
};

}  // namespace aiw::test
