// Anatomy manifest reader (see anatomy_manifest.hpp and docs/anatomy-manifest.md): parses the
// JSON, checks every key and value, loads the OBJ files and glTF mesh nodes it names, maps them
// into the skin's bind frame, resolves joints, and builds β from a preset and explicit values.
#include "io/anatomy_manifest.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/beta_presets.hpp"
#include "io/obj_io.hpp"

namespace aiw {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Small helpers

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// "a, b, c" (at most `max` items, then "... (N in all)").
std::string join_names(const std::vector<std::string>& names, size_t max = 12) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < max; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max) out += ", ... (" + std::to_string(names.size()) + " in all)";
  return out.empty() ? "(none)" : out;
}

std::string type_name(const json& v) {
  if (v.is_string()) return "the string " + v.dump();
  if (v.is_boolean()) return std::string("the boolean ") + (v.get<bool>() ? "true" : "false");
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return v.dump();
}

std::string fmt_vec(const glm::dvec3& v) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

// Everything the parser needs to report an error in the manifest's own terms.
struct Context {
  std::string file;                     // manifest path, as given
  fs::path dir;                         // its folder: mesh paths are relative to it
  const AnatomyFiles* files = nullptr;  // set: the manifest's text and meshes come from memory, no file is opened

  [[noreturn]] void error(const std::string& where, const std::string& what) const {
    fail(ErrorKind::Input, file + ": " + where + ": " + what);
  }

  // Rejects keys not in `allowed` (keys starting with '_' are free-form comments).
  void check_keys(const json& obj, const std::vector<std::string>& allowed, const std::string& where) const {
    for (const auto& [key, value] : obj.items()) {
      if (!key.empty() && key[0] == '_') continue;
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string hint;
      for (const auto& a : allowed)
        if (lower(a) == lower(key)) hint = " (did you mean " + quote(a) + "? keys are case-sensitive)";
      error(where, "unknown key " + quote(key) + hint + "; allowed keys: " + join_names(allowed) +
                       " (keys starting with '_' are comments)");
    }
  }

  const json& require(const json& obj, const std::string& key, const std::string& where,
                      const std::string& what_to_do) const {
    const auto it = obj.find(key);
    if (it == obj.end()) error(where, "missing " + quote(key) + "; " + what_to_do);
    return *it;
  }

  std::string string_value(const json& v, const std::string& where) const {
    if (!v.is_string()) error(where, "must be a string, not " + type_name(v));
    return v.get<std::string>();
  }

  double number_value(const json& v, const std::string& where) const {
    if (!v.is_number()) error(where, "must be a number, not " + type_name(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) error(where, "must be a finite number");
    return d;
  }

  std::vector<double> numbers(const json& v, size_t n, const std::string& where) const {
    if (!v.is_array() || v.size() != n) error(where, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) out.push_back(number_value(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// Units and transform

double metres_per_unit(const Context& ctx, const json& v, const std::string& where) {
  const std::string what_to_do = "use \"m\", \"cm\", \"mm\" or a positive number of metres per unit";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "m") return 1.0;
    if (s == "cm") return 0.01;
    if (s == "mm") return 0.001;
    ctx.error(where, "unknown unit " + quote(s) + "; " + what_to_do);
  }
  if (v.is_number()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d > 0.0) return d;
    ctx.error(where, "a unit must be a positive number of metres; " + what_to_do);
  }
  ctx.error(where, "must be a unit, not " + type_name(v) + "; " + what_to_do);
}

// Rotation matrix of a unit quaternion (x, y, z, w).
glm::dmat3 quat_matrix(double x, double y, double z, double w) {
  glm::dmat3 r;  // r[column][row]
  r[0][0] = 1 - 2 * (y * y + z * z);
  r[0][1] = 2 * (x * y + z * w);
  r[0][2] = 2 * (x * z - y * w);
  r[1][0] = 2 * (x * y - z * w);
  r[1][1] = 1 - 2 * (x * x + z * z);
  r[1][2] = 2 * (y * z + x * w);
  r[2][0] = 2 * (x * z + y * w);
  r[2][1] = 2 * (y * z - x * w);
  r[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

// T * R * S from glTF-style translation / rotation (x,y,z,w) / scale vectors (empty = identity).
glm::dmat4 trs_matrix(const std::vector<double>& t, const std::vector<double>& q, const std::vector<double>& s) {
  glm::dmat3 rs(1.0);
  if (q.size() == 4) rs = quat_matrix(q[0], q[1], q[2], q[3]);
  if (s.size() == 3)
    for (int c = 0; c < 3; ++c) rs[c] *= s[c];
  glm::dmat4 m(rs);
  if (t.size() == 3) m[3] = glm::dvec4(t[0], t[1], t[2], 1.0);
  return m;
}

glm::dmat4 parse_transform(const Context& ctx, const json& v) {
  const std::string where = "transform";
  if (!v.is_object())
    ctx.error(where, "must be an object: {\"matrix\": [16 numbers]} or {\"translation\", \"rotation\", \"scale\"}");
  ctx.check_keys(v, {"matrix", "translation", "rotation", "scale"}, where);
  const bool has_trs = v.contains("translation") || v.contains("rotation") || v.contains("scale");
  if (v.contains("matrix")) {
    if (has_trs) ctx.error(where, "give either \"matrix\" or translation/rotation/scale, not both");
    const auto a = ctx.numbers(v["matrix"], 16, "transform.matrix");
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = a[c * 4 + r];  // column-major, as in glTF
    if (std::abs(m[0][3]) > 1e-9 || std::abs(m[1][3]) > 1e-9 || std::abs(m[2][3]) > 1e-9 ||
        std::abs(m[3][3] - 1.0) > 1e-9)
      ctx.error("transform.matrix",
                "is not affine: elements 3, 7, 11, 15 (the last row, column-major) must be 0, 0, 0, 1; "
                "check that the matrix is written column by column");
    if (std::abs(glm::determinant(glm::dmat3(m))) < 1e-12)
      ctx.error("transform.matrix", "is singular (it flattens the anatomy); check the matrix");
    return m;
  }
  std::vector<double> t, q, s;
  if (v.contains("translation")) t = ctx.numbers(v["translation"], 3, "transform.translation");
  if (v.contains("rotation")) {
    q = ctx.numbers(v["rotation"], 4, "transform.rotation");
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(len - 1.0) > 1e-3)
      ctx.error("transform.rotation", "must be a unit quaternion [x, y, z, w], its length is " + std::to_string(len));
    for (double& c : q) c /= len;
  }
  if (v.contains("scale")) {
    s = ctx.numbers(v["scale"], 3, "transform.scale");
    for (double c : s)
      if (c == 0.0) ctx.error("transform.scale", "a scale of 0 flattens the anatomy; use non-zero factors");
  }
  return trs_matrix(t, q, s);
}

// ---------------------------------------------------------------------------------------------
// Mesh helpers

// Keeps the triangles for which `keep(triangle index)` holds and drops unreferenced vertices.
template <class Pred>
TriMesh filter_triangles(const TriMesh& in, Pred keep) {
  TriMesh out;
  std::vector<uint32_t> remap(in.positions.size(), UINT32_MAX);
  for (size_t t = 0; t < in.triangles.size(); ++t) {
    if (!keep(t)) continue;
    glm::uvec3 tri;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = in.triangles[t][k];
      if (remap[v] == UINT32_MAX) {
        remap[v] = static_cast<uint32_t>(out.positions.size());
        out.positions.push_back(in.positions[v]);
      }
      tri[k] = remap[v];
    }
    out.triangles.push_back(tri);
  }
  return out;
}

// Maps every position by `m` (in double), reversing the winding when `m` mirrors.
void transform_mesh(TriMesh& mesh, const glm::dmat4& m) {
  for (auto& p : mesh.positions) p = glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0));
  if (glm::determinant(glm::dmat3(m)) < 0.0)
    for (auto& t : mesh.triangles) std::swap(t.y, t.z);
}

bool boxes_overlap(const glm::dvec3& a0, const glm::dvec3& a1, const glm::dvec3& b0, const glm::dvec3& b1) {
  for (int k = 0; k < 3; ++k)
    if (a1[k] < b0[k] || b1[k] < a0[k]) return false;
  return true;
}

// One clause of "keep": axis in {0,1,2}, min <= centroid[axis] <= max (in anatomy file units).
struct KeepClause {
  int axis = 0;
  double min = -INFINITY, max = INFINITY;
  std::string text() const {
    std::ostringstream s;
    s << "xyz"[axis];
    if (std::isfinite(min)) s << " >= " << min;
    if (std::isfinite(min) && std::isfinite(max))
      s << " and "
        << "xyz"[axis];
    if (std::isfinite(max)) s << " <= " << max;
    return s.str();
  }
};

std::vector<KeepClause> parse_keep(const Context& ctx, const json& v, const std::string& where) {
  std::vector<KeepClause> clauses;
  const json list = v.is_array() ? v : json::array({v});
  for (size_t i = 0; i < list.size(); ++i) {
    const json& c = list[i];
    const std::string w = v.is_array() ? where + ".keep[" + std::to_string(i) + "]" : where + ".keep";
    if (!c.is_object()) ctx.error(w, "must be an object like {\"axis\": \"x\", \"max\": 0}, not " + type_name(c));
    ctx.check_keys(c, {"axis", "min", "max"}, w);
    KeepClause k;
    const std::string axis =
        ctx.string_value(ctx.require(c, "axis", w, "say which coordinate to clip: \"x\", \"y\" or \"z\""), w + ".axis");
    if (axis == "x" || axis == "X")
      k.axis = 0;
    else if (axis == "y" || axis == "Y")
      k.axis = 1;
    else if (axis == "z" || axis == "Z")
      k.axis = 2;
    else
      ctx.error(w + ".axis", "unknown axis " + quote(axis) + "; use \"x\", \"y\" or \"z\"");
    if (!c.contains("min") && !c.contains("max"))
      ctx.error(w, "needs \"min\", \"max\" or both (in the units of the anatomy files)");
    if (c.contains("min")) k.min = ctx.number_value(c["min"], w + ".min");
    if (c.contains("max")) k.max = ctx.number_value(c["max"], w + ".max");
    if (k.min > k.max) ctx.error(w, "\"min\" is greater than \"max\"; nothing would be kept");
    clauses.push_back(k);
  }
  return clauses;
}

// ---------------------------------------------------------------------------------------------
// glTF mesh nodes

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[c * 4 + r];
    return m;
  }
  return trs_matrix(n.translation.size() == 3 ? n.translation : std::vector<double>{},
                    n.rotation.size() == 4 ? n.rotation : std::vector<double>{},
                    n.scale.size() == 3 ? n.scale : std::vector<double>{});
}

// World matrix of every node in the file's rest pose (parents found from the children lists).
std::vector<glm::dmat4> world_matrices(const tinygltf::Model& model) {
  const size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : model.nodes[i].children)
      if (c >= 0 && static_cast<size_t>(c) < n && parent[c] < 0) parent[c] = static_cast<int>(i);
  std::vector<glm::dmat4> world(n);
  std::vector<char> done(n, 0);
  for (size_t i = 0; i < n; ++i) {
    // Walk up to the first computed ancestor (bounded by n, so a malformed cycle cannot hang us).
    std::vector<int> chain;
    int k = static_cast<int>(i);
    while (k >= 0 && !done[k] && chain.size() <= n) {
      chain.push_back(k);
      k = parent[k];
    }
    glm::dmat4 m = (k >= 0 && done[k]) ? world[k] : glm::dmat4(1.0);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      m = m * local_matrix(model.nodes[*it]);
      world[*it] = m;
      done[*it] = 1;
    }
  }
  return world;
}

// A bounds-checked accessor of a glTF primitive: its element 0, stride and count. `pw` names the primitive.
struct AccessorView {
  const unsigned char* data;
  size_t stride, count;
};
AccessorView accessor_view(const Context& ctx, const tinygltf::Model& model, int index, const std::string& what,
                           const std::string& pw) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
    ctx.error(pw, what + " accessor " + std::to_string(index) + " does not exist; the glTF is malformed");
  const tinygltf::Accessor& acc = model.accessors[index];
  if (acc.sparse.isSparse)
    ctx.error(pw, what + " accessor is sparse, which is not supported; export without sparse accessors");
  if (acc.bufferView < 0 || static_cast<size_t>(acc.bufferView) >= model.bufferViews.size())
    ctx.error(pw, what + " accessor has no buffer view; export the mesh with its data");
  const tinygltf::BufferView& bv = model.bufferViews[acc.bufferView];
  if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size())
    ctx.error(pw, what + " buffer view refers to a missing buffer; the glTF is malformed");
  const auto& data = model.buffers[bv.buffer].data;
  const int elem = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(acc.componentType)) *
                   tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
  if (elem <= 0) ctx.error(pw, what + " accessor has an unknown component type or type");
  const size_t stride = bv.byteStride ? bv.byteStride : static_cast<size_t>(elem);
  if (stride < static_cast<size_t>(elem)) ctx.error(pw, what + " buffer view stride is smaller than one element");
  const size_t begin = bv.byteOffset + acc.byteOffset;
  const size_t need = acc.count == 0 ? 0 : stride * (acc.count - 1) + static_cast<size_t>(elem);
  if (acc.byteOffset + need > bv.byteLength || begin + need > data.size())
    ctx.error(pw, what + " accessor runs past the end of its buffer; the glTF is truncated or corrupt");
  return {data.data() + begin, stride, acc.count};
}

// The vertex indices of a primitive (0..vertices-1 when it has none), each checked against `vertices`.
std::vector<uint32_t> primitive_indices(const Context& ctx, const tinygltf::Model& model,
                                        const tinygltf::Primitive& prim, size_t vertices, const std::string& pw) {
  std::vector<uint32_t> idx;
  if (prim.indices < 0) {
    for (size_t i = 0; i < vertices; ++i) idx.push_back(static_cast<uint32_t>(i));
    return idx;
  }
  const auto [idata, istride, icount] = accessor_view(ctx, model, prim.indices, "index", pw);
  const tinygltf::Accessor& iacc = model.accessors[prim.indices];
  for (size_t i = 0; i < icount; ++i) {
    const unsigned char* e = idata + i * istride;
    uint32_t v = 0;
    switch (iacc.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *e; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, e, 2);
        v = s;
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&v, e, 4); break;
      default: ctx.error(pw, "indices are not unsigned byte, short or int; the glTF is malformed");
    }
    if (v >= vertices)
      ctx.error(pw, "index " + std::to_string(v) + " is past the " + std::to_string(vertices) +
                        " vertices; the glTF is corrupt");
    idx.push_back(v);
  }
  return idx;
}

// Triangles of a list, strip or fan of indices, offset by `base`, appended to `out`.
void add_triangles(int mode, const std::vector<uint32_t>& idx, uint32_t base, TriMesh& out) {
  const auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    out.triangles.emplace_back(base + a, base + b, base + c);
  };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < idx.size(); i += 3) add(idx[i], idx[i + 1], idx[i + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < idx.size(); ++i)
      i % 2 == 0 ? add(idx[i], idx[i + 1], idx[i + 2]) : add(idx[i + 1], idx[i], idx[i + 2]);
  } else {
    for (size_t i = 1; i + 1 < idx.size(); ++i) add(idx[0], idx[i], idx[i + 1]);
  }
}

// The POSITIONs and triangles of a glTF mesh, as stored (no node transform).
TriMesh gltf_mesh_triangles(const Context& ctx, const tinygltf::Model& model, int mesh_index, const std::string& where,
                            std::vector<std::string>& warnings) {
  const tinygltf::Mesh& mesh = model.meshes[mesh_index];
  const std::string mesh_name =
      "mesh " + std::to_string(mesh_index) + (mesh.name.empty() ? "" : " " + quote(mesh.name));
  TriMesh out;
  for (size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& prim = mesh.primitives[p];
    const std::string pw = where + ": glTF " + mesh_name + " primitive " + std::to_string(p);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warnings.push_back(ctx.file + ": " + pw + ": not triangles (mode " + std::to_string(mode) + "), skipped");
      continue;
    }
    const auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) ctx.error(pw, "has no POSITION attribute; the glTF is malformed");
    const auto [pdata, pstride, pcount] = accessor_view(ctx, model, pos_it->second, "POSITION", pw);
    const tinygltf::Accessor& pacc = model.accessors[pos_it->second];
    if (pacc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pacc.type != TINYGLTF_TYPE_VEC3)
      ctx.error(pw, "POSITION is not float VEC3 (quantized positions are not supported); export float positions");
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    for (size_t i = 0; i < pcount; ++i) {
      float xyz[3];
      std::memcpy(xyz, pdata + i * pstride, sizeof xyz);
      out.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    add_triangles(mode, primitive_indices(ctx, model, prim, pcount, pw), base, out);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Entries (bones and muscles share everything but the joint)

struct EntryMeshes {
  std::vector<std::string> obj_paths;  // as written
  std::vector<int> nodes;              // glTF node indices
  std::vector<std::string> node_labels;
  std::vector<KeepClause> keep;
};

struct Loader {
  Loader(Context c, const GltfDocument& d) : ctx(std::move(c)), doc(d) {}

  Context ctx;
  const GltfDocument& doc;
  double obj_scale = 1.0;  // metres_per_unit(units) / metres_per_unit(skin_units)
  glm::dmat4 transform{1.0};
  bool have_units = false;
  std::map<std::string, TriMesh> obj_cache;  // by resolved path
  std::vector<glm::dmat4> node_world;        // filled on first use
  std::vector<std::string> warnings;

  int find_node(const json& v, const std::string& where) {
    const auto& nodes = doc.model.nodes;
    if (v.is_number_integer()) {
      const long long i = v.get<long long>();
      if (i < 0 || static_cast<size_t>(i) >= nodes.size())
        ctx.error(where, "node index " + std::to_string(i) + " is not a node of the glTF (it has " +
                             std::to_string(nodes.size()) + " nodes)");
      return static_cast<int>(i);
    }
    if (!v.is_string()) ctx.error(where, "a glTF node is given by its name or index, not " + type_name(v));
    const std::string name = v.get<std::string>();
    std::vector<int> hits;
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].name == name) hits.push_back(static_cast<int>(i));
    if (hits.size() > 1)
      ctx.error(where, "several glTF nodes are called " + quote(name) + "; give the node's index instead");
    if (hits.empty()) {
      std::vector<std::string> mesh_nodes, similar;
      const std::string key = anatomy_name_key(name);
      for (const auto& n : nodes) {
        if (n.mesh < 0) continue;
        mesh_nodes.push_back(n.name);
        const std::string k = anatomy_name_key(n.name);
        if (!k.empty() && !key.empty() && (k.find(key) != std::string::npos || key.find(k) != std::string::npos))
          similar.push_back(n.name);
      }
      ctx.error(where, "no glTF node is called " + quote(name) + "; " +
                           (similar.empty() ? "mesh nodes of the glTF: " + join_names(mesh_nodes)
                                            : "similar mesh nodes: " + join_names(similar)));
    }
    return hits[0];
  }

  EntryMeshes parse_meshes(const json& e, const std::string& where) {
    EntryMeshes m;
    if (e.contains("meshes")) {
      const json& list = e["meshes"];
      if (!list.is_array()) ctx.error(where + ".meshes", "must be an array of OBJ file paths");
      for (size_t i = 0; i < list.size(); ++i)
        m.obj_paths.push_back(ctx.string_value(list[i], where + ".meshes[" + std::to_string(i) + "]"));
    }
    if (e.contains("gltf_nodes")) {
      const json& list = e["gltf_nodes"];
      if (!list.is_array()) ctx.error(where + ".gltf_nodes", "must be an array of glTF node names");
      for (size_t i = 0; i < list.size(); ++i) {
        const int n = find_node(list[i], where + ".gltf_nodes[" + std::to_string(i) + "]");
        m.nodes.push_back(n);
        m.node_labels.push_back(list[i].is_string() ? list[i].get<std::string>() : "#" + std::to_string(n));
      }
    }
    if (m.obj_paths.empty() && m.nodes.empty())
      ctx.error(where, "has no mesh; add \"meshes\": [\"file.obj\", ...] or \"gltf_nodes\": [\"node name\", ...]");
    if (e.contains("keep")) {
      if (m.obj_paths.empty())
        ctx.error(where + ".keep", "clips OBJ meshes only, and this entry has none; remove \"keep\"");
      m.keep = parse_keep(ctx, e["keep"], where);
    }
    if (!m.obj_paths.empty() && !have_units)
      ctx.error("units", "missing \"units\" for the OBJ files; add \"units\": \"mm\" (BodyParts3D), \"cm\" or \"m\"");
    return m;
  }

  // An OBJ of an in-memory manifest: looked up by its path as written, made lexically normal; absolute
  // paths and paths leaving the manifest's folder name nothing.
  const TriMesh& obj_in_memory(const std::string& written, const std::string& where) {
    const std::string key = fs::path(written).lexically_normal().generic_string();
    if (auto it = obj_cache.find(key); it != obj_cache.end()) return it->second;
    const auto file = ctx.files->meshes.find(key);
    if (fs::path(written).is_absolute() || key.rfind("..", 0) == 0 || file == ctx.files->meshes.end()) {
      std::string names;
      for (const auto& [name, text] : ctx.files->meshes) names += (names.empty() ? "" : ", ") + quote(name);
      ctx.error(where, "mesh file " + quote(written) +
                           " was not uploaded with the manifest; upload it as a part named " +
                           "by its path relative to the manifest (uploaded: " + (names.empty() ? "none" : names) + ")");
    }
    try {
      return obj_cache.emplace(key, load_obj_text(file->second, key)).first->second;
    } catch (const Error& e) {
      ctx.error(where, e.what());
    }
  }

  const TriMesh& obj(const std::string& written, const std::string& where) {
    if (ctx.files) return obj_in_memory(written, where);
    fs::path p = fs::path(written);
    if (p.is_relative()) p = ctx.dir / p;
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(p, ec);
    const std::string key = (ec ? p : resolved).string();
    if (auto it = obj_cache.find(key); it != obj_cache.end()) return it->second;
    if (!fs::is_regular_file(p, ec))
      ctx.error(where, "mesh file " + quote(written) + " (" + p.string() +
                           ") does not exist; paths are relative to the manifest's folder");
    try {
      return obj_cache.emplace(key, load_obj(p.string())).first->second;
    } catch (const Error& e) {
      ctx.error(where, e.what());
    }
  }

  // The entry's meshes, merged, in the skin's frame and units. `source` gets a readable summary.
  TriMesh load_meshes(const EntryMeshes& m, const std::string& where, std::string& source) {
    TriMesh from_obj;
    std::vector<std::string> parts;
    for (const auto& path : m.obj_paths) {
      from_obj.append(obj(path, where));
      parts.push_back(path);
    }
    if (!m.keep.empty()) {
      const auto inside = [&](size_t t) {
        const glm::uvec3 tri = from_obj.triangles[t];
        const glm::dvec3 c = (glm::dvec3(from_obj.positions[tri.x]) + glm::dvec3(from_obj.positions[tri.y]) +
                              glm::dvec3(from_obj.positions[tri.z])) /
                             3.0;
        for (const auto& k : m.keep)
          if (!(c[k.axis] >= k.min && c[k.axis] <= k.max)) return false;
        return true;
      };
      const glm::dvec3 lo = from_obj.bbox_min(), hi = from_obj.bbox_max();
      from_obj = filter_triangles(from_obj, inside);
      std::string clip;
      for (const auto& k : m.keep) clip += (clip.empty() ? "" : ", ") + k.text();
      if (from_obj.triangles.empty())
        ctx.error(where, "no triangle is left after \"keep\" (" + clip + "); the meshes span " + fmt_vec(lo) + " to " +
                             fmt_vec(hi) + " in the units of the files; adjust the clip");
      parts.back() += " (keep " + clip + ")";
    }
    transform_mesh(from_obj, transform * glm::dmat4(glm::dmat3(obj_scale)));

    TriMesh out = std::move(from_obj);
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      const int n = m.nodes[i];
      const tinygltf::Node& node = doc.model.nodes[n];
      const std::string nw = where + ".gltf_nodes[" + std::to_string(i) + "] " + quote(m.node_labels[i]);
      if (node.mesh < 0 || static_cast<size_t>(node.mesh) >= doc.model.meshes.size())
        ctx.error(nw, "the glTF node has no mesh; name the node that holds the bone's mesh");
      TriMesh t = gltf_mesh_triangles(ctx, doc.model, node.mesh, nw, warnings);
      if (t.triangles.empty()) ctx.error(nw, "the node's mesh has no triangles");
      // A skinned mesh's positions are already in bind space (glTF spec: its node transform is ignored).
      if (node.skin < 0) {
        if (node_world.empty()) node_world = world_matrices(doc.model);
        transform_mesh(t, node_world[n]);
      }
      out.append(t);
      parts.push_back("gltf node " + quote(m.node_labels[i]));
    }
    check_mesh(out, ctx.file + ": " + where);
    source.clear();
    for (const auto& p : parts) source += (source.empty() ? "" : ", ") + p;
    return out;
  }
};

// Finds `joint` among the skins' joints (optionally only in skin `skin_filter`).
void resolve_joint(Loader& L, AnatomyBone& bone, int skin_filter, const std::string& where) {
  const auto& skins = L.doc.skins;
  if (skins.empty()) L.ctx.error(where, "the glTF has no skin, so no joint can be named; use a skinned glTF");
  std::vector<std::pair<int, int>> hits;
  for (size_t s = 0; s < skins.size(); ++s) {
    if (skin_filter >= 0 && static_cast<int>(s) != skin_filter) continue;
    for (size_t j = 0; j < skins[s].joints.size(); ++j)
      if (skins[s].joints[j].name == bone.joint) hits.emplace_back(static_cast<int>(s), static_cast<int>(j));
  }
  if (hits.empty()) {
    std::vector<std::string> all, similar;
    const std::string key = anatomy_name_key(bone.joint);
    for (size_t s = 0; s < skins.size(); ++s) {
      if (skin_filter >= 0 && static_cast<int>(s) != skin_filter) continue;
      for (const auto& j : skins[s].joints) {
        if (std::find(all.begin(), all.end(), j.name) != all.end()) continue;
        all.push_back(j.name);
        const std::string k = anatomy_name_key(j.name);
        if (!k.empty() && !key.empty() && (k.find(key) != std::string::npos || key.find(k) != std::string::npos))
          similar.push_back(j.name);
      }
    }
    const std::string in = skin_filter >= 0 ? "skin " + std::to_string(skin_filter) : "any skin of the glTF";
    L.ctx.error(where, "joint " + quote(bone.joint) + " is not a joint of " + in + "; " +
                           (similar.empty() ? "its joints are: " + join_names(all, 20)
                                            : "similar joints: " + join_names(similar) +
                                                  " (names are case-sensitive); use the exact name"));
  }
  bone.skin = hits[0].first;
  bone.joint_index = hits[0].second;
  if (hits.size() > 1) {
    std::string list;
    for (const auto& [s, j] : hits)
      list += (list.empty() ? "" : ", ") + std::string("skin ") + std::to_string(s) + " joint " + std::to_string(j);
    L.warnings.push_back(L.ctx.file + ": " + where + ": joint " + quote(bone.joint) + " occurs more than once (" +
                         list + "); using skin " + std::to_string(bone.skin) + " joint " +
                         std::to_string(bone.joint_index) + " (add \"skin\": <index> to choose the skin)");
  }
}

int parse_skin_filter(Loader& L, const json& v, const std::string& where) {
  const auto& skins = L.doc.skins;
  if (v.is_number_integer()) {
    const long long s = v.get<long long>();
    if (s < 0 || static_cast<size_t>(s) >= skins.size())
      L.ctx.error(where,
                  "skin " + std::to_string(s) + " does not exist (the glTF has " + std::to_string(skins.size()) + ")");
    return static_cast<int>(s);
  }
  if (v.is_string()) {
    for (size_t s = 0; s < skins.size(); ++s)
      if (skins[s].name == v.get<std::string>()) return static_cast<int>(s);
    L.ctx.error(where, "no skin is called " + v.dump() + "; give the skin's index instead");
  }
  L.ctx.error(where, "a skin is given by its index or name, not " + type_name(v));
}

std::string entry_label(const std::string& list, size_t i, const std::string& name) {
  return list + "[" + std::to_string(i) + "]" + (name.empty() ? "" : " " + quote(name));
}

// ---------------------------------------------------------------------------------------------
// β

// The manifest's bones and muscles by name key (anatomy_name_key), for beta.
struct BetaNames {
  std::map<std::string, int> bone_by_key, muscle_by_key;
  std::vector<std::string> bone_names, muscle_names;
  explicit BetaNames(const Anatomy& a) {
    for (size_t b = 0; b < a.bones.size(); ++b) {
      bone_by_key[anatomy_name_key(a.bones[b].name)] = static_cast<int>(b);
      bone_names.push_back(a.bones[b].name);
    }
    for (size_t m = 0; m < a.muscles.size(); ++m) {
      muscle_by_key[anatomy_name_key(a.muscles[m].name)] = static_cast<int>(m);
      muscle_names.push_back(a.muscles[m].name);
    }
  }
  int bone(const std::string& name) const { return find(bone_by_key, name); }
  int muscle(const std::string& name) const { return find(muscle_by_key, name); }
  static int find(const std::map<std::string, int>& by_key, const std::string& name) {
    const auto it = by_key.find(anatomy_name_key(name));
    return it == by_key.end() ? -1 : it->second;
  }
};

// beta.preset: the preset's values for the bones and muscles the manifest has; a warning names the others.
void apply_beta_preset(Loader& L, const json& v, const BetaNames& names, Anatomy& a, std::vector<char>& covered) {
  const Context& ctx = L.ctx;
  const std::string name = ctx.string_value(v["preset"], "beta.preset");
  const BetaPreset* preset = find_beta_preset(name);
  if (!preset)
    ctx.error("beta.preset", "unknown preset " + quote(name) + "; known presets: " + join_names(beta_preset_names()));
  std::vector<std::string> absent_bones, absent_muscles;
  std::vector<int> muscle_map;
  for (const auto& m : preset->muscles) {
    muscle_map.push_back(names.muscle(m));
    if (muscle_map.back() < 0)
      absent_muscles.push_back(m);
    else
      covered[muscle_map.back()] = 1;
  }
  for (size_t pb = 0; pb < preset->bones.size(); ++pb) {
    const int b = names.bone(preset->bones[pb]);
    if (b < 0) {
      absent_bones.push_back(preset->bones[pb]);
      continue;
    }
    for (size_t pm = 0; pm < preset->muscles.size(); ++pm)
      if (muscle_map[pm] >= 0) a.beta[b][muscle_map[pm]] = preset->beta[pb][pm];
  }
  if (!absent_bones.empty() || !absent_muscles.empty()) {
    std::string what;
    if (!absent_bones.empty()) what = "bones " + join_names(absent_bones, 100);
    if (!absent_muscles.empty()) what += (what.empty() ? "" : "; ") + ("muscles " + join_names(absent_muscles, 100));
    L.warnings.push_back(ctx.file + ": beta.preset " + quote(preset->name) +
                         ": not in the manifest, so ignored: " + what);
  }
}

// beta.values: {"<bone>": {"<muscle>": β}}, each name checked, each β a finite number >= 0.
void apply_beta_values(const Context& ctx, const json& values, const BetaNames& names, Anatomy& a,
                       std::vector<char>& covered) {
  if (!values.is_object())
    ctx.error("beta.values", "must be an object keyed bone first: {\"<bone>\": {\"<muscle>\": β}}");
  for (const auto& [bone_name, row] : values.items()) {
    if (!bone_name.empty() && bone_name[0] == '_') continue;
    const std::string bw = "beta.values " + quote(bone_name);
    const int b = names.bone(bone_name);
    if (b < 0) {
      const bool is_muscle = names.muscle(bone_name) >= 0;
      ctx.error(
          bw,
          quote(bone_name) + " is not a bone of this manifest" +
              (is_muscle ? " (it is a muscle: beta.values is keyed bone first, {\"<bone>\": {\"<muscle>\": β}})" : "") +
              "; bones: " + join_names(names.bone_names, 100));
    }
    if (!row.is_object()) ctx.error(bw, "must be an object {\"<muscle>\": β, ...}, not " + type_name(row));
    for (const auto& [muscle_name, beta] : row.items()) {
      if (!muscle_name.empty() && muscle_name[0] == '_') continue;
      const std::string mw = bw + " " + quote(muscle_name);
      const int m = names.muscle(muscle_name);
      if (m < 0)
        ctx.error(mw, quote(muscle_name) +
                          " is not a muscle of this manifest; muscles: " + join_names(names.muscle_names, 100));
      if (!beta.is_number())
        ctx.error(mw, "β must be a number >= 0, not " + type_name(beta) + "; write it without quotes, e.g. 1.0");
      const double d = beta.get<double>();
      if (!std::isfinite(d) || d < 0.0)
        ctx.error(mw, "β must be a finite number >= 0, not " + beta.dump() + "; β = 0 means the muscle adds no cost");
      a.beta[b][m] = d;
      covered[m] = 1;
    }
  }
}

void parse_beta(Loader& L, const json& v, Anatomy& a) {
  const Context& ctx = L.ctx;
  if (!v.is_object()) ctx.error("beta", "must be an object: {\"preset\": ..., \"values\": {bone: {muscle: β}}}");
  ctx.check_keys(v, {"preset", "values"}, "beta");
  const BetaNames names(a);
  std::vector<char> muscle_covered(a.muscles.size(), 0);  // named by the preset or by values
  if (v.contains("preset")) apply_beta_preset(L, v, names, a, muscle_covered);
  if (v.contains("values")) apply_beta_values(ctx, v["values"], names, a, muscle_covered);
  if (v.contains("preset")) {
    std::vector<std::string> uncovered;
    for (size_t m = 0; m < a.muscles.size(); ++m)
      if (!muscle_covered[m]) uncovered.push_back(a.muscles[m].name);
    if (!uncovered.empty())
      L.warnings.push_back(ctx.file +
                           ": beta: muscles in neither the preset nor beta.values, so β = 0 for every bone: " +
                           join_names(uncovered, 100));
  }
}

// ---------------------------------------------------------------------------------------------

std::string read_manifest_text(const Context& ctx) {
  if (ctx.files) return ctx.files->manifest;
  std::error_code ec;
  if (!fs::is_regular_file(ctx.file, ec))
    fail(ErrorKind::Input, ctx.file + ": the anatomy manifest does not exist; check the path");
  std::ifstream in(ctx.file, std::ios::binary);
  if (!in) fail(ErrorKind::Input, ctx.file + ": cannot open the anatomy manifest");
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

json parse_json_file(const Context& ctx) {
  const std::string text = read_manifest_text(ctx);
  try {
    return json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (const auto p = what.find("] "); what.rfind("[json.exception", 0) == 0 && p != std::string::npos)
      what = what.substr(p + 2);
    fail(ErrorKind::Input,
         ctx.file + ": not valid JSON: " + what + "; fix the syntax (// and /* */ comments are allowed)");
  } catch (const json::exception& e) {
    // e.g. out_of_range 406 "number overflow parsing '1e999'"
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    fail(ErrorKind::Input, ctx.file + ": not valid JSON: " + what + "; use finite numbers");
  }
}

// Names are unique over bones and muscles together, compared as anatomy_name_key does.
struct EntryNames {
  const Context& ctx;
  std::map<std::string, std::string> owner;  // name key -> the entry that has it
  void claim(const std::string& name, const std::string& where) {
    const std::string key = anatomy_name_key(name);
    if (key.empty()) ctx.error(where, "the name must contain a letter or digit");
    const auto [it, fresh] = owner.emplace(key, where);
    if (!fresh)
      ctx.error(where,
                "the name is also used by " + it->second +
                    " (names are compared ignoring case, spaces, '_', '-', '(' and ')'); give each entry its own name");
  }
  std::string of(const json& e, const std::string& label) const {
    return ctx.string_value(ctx.require(e, "name", label, "give the entry a \"name\""), label + ".name");
  }
};

// The top level's version, units and transform, into the loader.
void parse_header(Loader& L, const json& root) {
  const Context& ctx = L.ctx;
  if (!root.is_object()) ctx.error("top level", "must be a JSON object {\"aiw_anatomy\": 1, ...}");
  ctx.check_keys(root, {"aiw_anatomy", "description", "units", "skin_units", "transform", "bones", "muscles", "beta"},
                 "top level");
  const json& version = ctx.require(root, "aiw_anatomy", "top level", "add \"aiw_anatomy\": 1 (the format version)");
  if (!version.is_number_integer() || version.get<long long>() != 1)
    ctx.error("aiw_anatomy", "version " + version.dump() + " is not supported; this aiw reads \"aiw_anatomy\": 1");
  if (root.contains("description")) ctx.string_value(root["description"], "description");
  double units = 1.0, skin_units = 1.0;
  if (root.contains("units")) {
    units = metres_per_unit(ctx, root["units"], "units");
    L.have_units = true;
  }
  if (root.contains("skin_units")) skin_units = metres_per_unit(ctx, root["skin_units"], "skin_units");
  L.obj_scale = units / skin_units;
  if (root.contains("transform")) L.transform = parse_transform(ctx, root["transform"]);
}

// "bones": each names a skin joint (one entry per joint) and its meshes.
void parse_bones(Loader& L, const json& root, EntryNames& names, Anatomy& a) {
  const Context& ctx = L.ctx;
  const json& bones = ctx.require(root, "bones", "top level", "list the bone meshes in \"bones\": [...]");
  if (!bones.is_array() || bones.empty())
    ctx.error("bones", "must be a non-empty array of {\"name\", \"joint\", \"meshes\" or \"gltf_nodes\"}");
  std::map<std::pair<int, int>, std::string> joint_owner;
  for (size_t i = 0; i < bones.size(); ++i) {
    const json& e = bones[i];
    std::string where = entry_label("bones", i, "");
    if (!e.is_object()) ctx.error(where, "must be an object {\"name\", \"joint\", \"meshes\"}, not " + type_name(e));
    AnatomyBone bone;
    bone.name = names.of(e, where);
    where = entry_label("bones", i, bone.name);
    ctx.check_keys(e, {"name", "joint", "skin", "meshes", "gltf_nodes", "keep"}, where);
    names.claim(bone.name, where);
    bone.joint = ctx.string_value(
        ctx.require(e, "joint", where, "name the skin joint this bone drives, e.g. \"joint\": \"upperarm_r\""),
        where + ".joint");
    const int skin_filter = e.contains("skin") ? parse_skin_filter(L, e["skin"], where + ".skin") : -1;
    resolve_joint(L, bone, skin_filter, where);
    const auto [it, fresh] = joint_owner.emplace(std::make_pair(bone.skin, bone.joint_index), where);
    if (!fresh)
      ctx.error(where, "joint " + quote(bone.joint) + " is already driven by " + it->second +
                           "; a joint takes one bone entry: put all its meshes in one entry's \"meshes\"");
    const EntryMeshes m = L.parse_meshes(e, where);
    bone.mesh = L.load_meshes(m, where, bone.source);
    a.bones.push_back(std::move(bone));
  }
}

// "muscles" (optional): each a name and its meshes.
void parse_muscles(Loader& L, const json& root, EntryNames& names, Anatomy& a) {
  const Context& ctx = L.ctx;
  if (!root.contains("muscles")) return;
  const json& muscles = root["muscles"];
  if (!muscles.is_array()) ctx.error("muscles", "must be an array of {\"name\", \"meshes\"}");
  for (size_t i = 0; i < muscles.size(); ++i) {
    const json& e = muscles[i];
    std::string where = entry_label("muscles", i, "");
    if (!e.is_object()) ctx.error(where, "must be an object {\"name\", \"meshes\"}, not " + type_name(e));
    AnatomyMuscle muscle;
    muscle.name = names.of(e, where);
    where = entry_label("muscles", i, muscle.name);
    ctx.check_keys(e, {"name", "meshes", "gltf_nodes", "keep"}, where);
    names.claim(muscle.name, where);
    const EntryMeshes m = L.parse_meshes(e, where);
    muscle.mesh = L.load_meshes(m, where, muscle.source);
    a.muscles.push_back(std::move(muscle));
  }
}

// A mesh far from the skin almost always means wrong units or transform: a warning says so early.
void warn_far_meshes(Loader& L, const GltfDocument& doc, const Anatomy& a) {
  if (doc.primitives.empty()) return;
  // Bounds over all skins, which bones and muscles are checked against: the bind binds the skins over one
  // skeleton together (pipeline/skin_groups.hpp), so a bone may lie in another skin's mesh than its
  // joint's (a femur in the trousers of a body split into several skins).
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : doc.primitives)
    for (const auto& v : p.positions) lo = glm::min(lo, glm::dvec3(v)), hi = glm::max(hi, glm::dvec3(v));
  if (!(lo.x <= hi.x)) return;
  const auto check = [&](const TriMesh& mesh, const std::string& what) {
    const glm::dvec3 a0 = mesh.bbox_min(), a1 = mesh.bbox_max();
    if (!boxes_overlap(a0, a1, lo, hi))
      L.warnings.push_back(L.ctx.file + ": " + what + ": its bounds " + fmt_vec(a0) + " to " + fmt_vec(a1) +
                           " do not overlap the skin's bounds " + fmt_vec(lo) + " to " + fmt_vec(hi) +
                           "; check \"units\", \"skin_units\" and \"transform\"");
  };
  for (size_t b = 0; b < a.bones.size(); ++b) check(a.bones[b].mesh, entry_label("bones", b, a.bones[b].name));
  for (size_t m = 0; m < a.muscles.size(); ++m) check(a.muscles[m].mesh, entry_label("muscles", m, a.muscles[m].name));
}

// The loader for a manifest on disk or in memory (context.files).
Anatomy load_anatomy_context(const Context& context, const GltfDocument& doc) {
  Loader L(context, doc);
  const Context& ctx = L.ctx;
  const json root = parse_json_file(ctx);
  parse_header(L, root);
  Anatomy a;
  a.path = context.file;
  EntryNames names{ctx, {}};
  parse_bones(L, root, names, a);
  parse_muscles(L, root, names, a);
  a.beta.assign(a.bones.size(), std::vector<double>(a.muscles.size(), 0.0));
  if (root.contains("beta"))
    parse_beta(L, root["beta"], a);
  else if (!a.muscles.empty())
    L.warnings.push_back(ctx.file +
                         ": there is no \"beta\", so every β is 0 and the muscles change nothing; "
                         "add \"beta\": {\"preset\": \"seed-table-1\"} or explicit values");
  warn_far_meshes(L, doc, a);
  a.warnings = std::move(L.warnings);
  return a;
}

}  // namespace

Anatomy load_anatomy(const std::string& manifest_path, const GltfDocument& doc) {
  return load_anatomy_context(Context{manifest_path, fs::path(manifest_path).parent_path()}, doc);
}

Anatomy load_anatomy_files(const AnatomyFiles& files, const std::string& label, const GltfDocument& doc) {
  Context ctx{label, fs::path()};
  ctx.files = &files;
  return load_anatomy_context(ctx, doc);
}

}  // namespace aiw
