// load_gltf: reads a .glb/.gltf with tinygltf and decodes what aiw needs from it: the skins (joints,
// parents, inverse bind and rest matrices), the node hierarchy and every skinned primitive's positions,
// triangles and original influences. Every accessor that is read is bounds-checked first, so a
// malformed file gives an aiw::Error(Input) naming the file and the object, never a crash.
// Also the node matrix helpers (node_local_matrix, node_world_matrices). Writing is in gltf_write.cpp.
#include "io/gltf_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace aiw {
namespace {

[[noreturn]] void input_error(const std::string& message) { fail(ErrorKind::Input, message); }

std::string quoted_name(const std::string& name) { return name.empty() ? "" : " '" + name + "'"; }

std::string mesh_label(const tinygltf::Model& model, int mesh, int primitive) {
  return "mesh " + std::to_string(mesh) + quoted_name(model.meshes[mesh].name) + " primitive " +
         std::to_string(primitive);
}

// ---------------------------------------------------------------------------------------------
// Reading the file

std::vector<unsigned char> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) input_error("cannot open " + path);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) input_error("cannot read " + path);
  return bytes;
}

bool is_glb(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

uint32_t read_u32_le(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// tinygltf rejects a truncated .glb too, but with a terse message; this one says what happened.
void check_glb_header(const std::string& path, const std::vector<unsigned char>& bytes) {
  if (bytes.size() < 20)
    input_error(path + " is truncated: a .glb needs at least 20 bytes of header, the file has " +
                std::to_string(bytes.size()) + "; download or export it again");
  uint32_t declared = read_u32_le(bytes.data() + 8);
  if (declared > bytes.size())
    input_error(path + " is truncated: its header says " + std::to_string(declared) + " bytes but the file has " +
                std::to_string(bytes.size()) + "; download or export it again");
}

// tinygltf copies "extras" and "extensions" into its own values recursively, one stack frame per level, so
// a small upload nesting arrays 100,000 deep overflows the stack and takes the whole server down. Real
// files nest a few levels (extras of a DCC tool a dozen at most); deeper JSON is refused before parsing.
constexpr int kMaxJsonDepth = 128;

void check_json_depth(const std::string& path, const unsigned char* json, size_t size) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const unsigned char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        input_error(path + ": the JSON nests arrays/objects more than " + std::to_string(kMaxJsonDepth) +
                    " levels deep (at byte " + std::to_string(i) + "); no glTF is that deep: the file is corrupt");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// The JSON of a .glb (its first chunk, clamped to the bytes present) or of a .gltf (all of it).
void check_model_json_depth(const std::string& path, const std::vector<unsigned char>& bytes) {
  if (!is_glb(bytes)) return check_json_depth(path, bytes.data(), bytes.size());
  if (bytes.size() < 20) return;  // check_glb_header refuses it
  check_json_depth(path, bytes.data() + 20, std::min(size_t(read_u32_le(bytes.data() + 12)), bytes.size() - 20));
}

// Keeps an image's encoded bytes as they are (no decoding), so that images are written back
// byte for byte and a texture aiw cannot decode never stops a bind. Images stored in a buffer
// view are left in their buffer and not copied.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && bytes != nullptr && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

void add_warnings(const std::string& path, const std::string& text, std::vector<std::string>& out) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
    if (!line.empty()) out.push_back(path + ": " + line);
}

// A file system for tinygltf that has no files: with it, a glTF from memory can name no path outside
// itself (external buffers fail as missing, external images are skipped with a warning).
bool no_file_exists(const std::string&, void*) { return false; }
std::string no_expand(const std::string& path, void*) { return path; }
bool no_read(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err) *err = "external file " + path + " refused: only self-contained glTF (.glb or data URIs) is read here";
  return false;
}
bool no_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed here";
  return false;
}

tinygltf::Model parse_model(const std::string& path, const std::vector<unsigned char>& bytes, std::string base_dir,
                            bool allow_files, std::vector<std::string>& warnings) {
  if (base_dir.empty()) base_dir = ".";

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_image_bytes, nullptr);
  if (!allow_files) loader.SetFsCallbacks({&no_file_exists, &no_expand, &no_read, &no_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (is_glb(bytes)) check_glb_header(path, bytes);
  check_model_json_depth(path, bytes);
  try {
    if (is_glb(bytes)) {
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                      unsigned(bytes.size()), base_dir);
    }
  } catch (const std::exception& e) {
    input_error(path + ": cannot parse: " + e.what());
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (err.empty()) err = "not a valid glTF file";
    input_error(path + ": cannot load: " + err);
  }
  // On success err holds only complaints tinygltf recovered from; one of them is wrong (the spec
  // makes skin.inverseBindMatrices optional), the rest become warnings.
  std::string kept_err;
  std::istringstream lines(err);
  for (std::string line; std::getline(lines, line);)
    if (line.find("'inverseBindMatrices' property is missing") == std::string::npos) kept_err += line + "\n";
  add_warnings(path, kept_err, warnings);
  add_warnings(path, warn, warnings);
  return model;
}

// Compressed meshes cannot be decoded here, and their extensions point into buffer views that
// save_gltf renumbers: refuse them up front with something to do.
void check_extensions(const std::string& path, const tinygltf::Model& model) {
  for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
    bool used = std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), ext) != model.extensionsUsed.end();
    if (used)
      input_error(path + " uses " + ext + ", which aiw does not read: decompress it first (for example " +
                  "`gltf-transform copy IN OUT` writes it uncompressed)");
  }
}

void check_buffer_views(const std::string& path, const tinygltf::Model& model) {
  for (size_t v = 0; v < model.bufferViews.size(); ++v) {
    const tinygltf::BufferView& view = model.bufferViews[v];
    std::string label = path + ": buffer view " + std::to_string(v);
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
      input_error(label + " refers to buffer " + std::to_string(view.buffer) + ", which does not exist");
    size_t size = model.buffers[view.buffer].data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
      input_error(label + " (bytes " + std::to_string(view.byteOffset) + ".." +
                  std::to_string(view.byteOffset + view.byteLength) + ") runs past the end of buffer " +
                  std::to_string(view.buffer) + " (" + std::to_string(size) +
                  " bytes): the file is truncated or corrupt; export it again");
  }
}

// ---------------------------------------------------------------------------------------------
// Accessors

// One accessor decoded to doubles: count elements of `components` values each, row after row.
// Normalized integers are mapped to [0,1] / [-1,1]; other integers keep their value.
struct AccessorValues {
  size_t count = 0;
  int components = 0;
  std::vector<double> values;
  double at(size_t element, int component) const { return values[element * components + component]; }
};

double read_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: return 0.0;  // rejected by element_layout before any read
  }
}

struct ElementLayout {
  int component_size = 0, components = 0;
  size_t element_size() const { return size_t(component_size) * components; }
};

ElementLayout element_layout(const tinygltf::Accessor& accessor, const std::string& label) {
  ElementLayout layout;
  layout.component_size = tinygltf::GetComponentSizeInBytes(uint32_t(accessor.componentType));
  layout.components = tinygltf::GetNumComponentsInType(uint32_t(accessor.type));
  if (layout.component_size <= 0 || accessor.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
    input_error(label + " has an invalid componentType " + std::to_string(accessor.componentType));
  if (layout.components <= 0) input_error(label + " has an invalid type " + std::to_string(accessor.type));
  bool matrix =
      accessor.type == TINYGLTF_TYPE_MAT2 || accessor.type == TINYGLTF_TYPE_MAT3 || accessor.type == TINYGLTF_TYPE_MAT4;
  if (matrix && accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    input_error(label + " is a matrix of integers, which aiw does not read; only float matrices are supported");
  return layout;
}

// Checks that `count` elements of `element_size` bytes, `stride` apart, starting at `offset`, fit in
// buffer view `view_index`, and returns a pointer to the first one.
const unsigned char* checked_view_data(const tinygltf::Model& model, int view_index, size_t offset, size_t count,
                                       size_t stride, size_t element_size, const std::string& label) {
  if (view_index < 0 || size_t(view_index) >= model.bufferViews.size())
    input_error(label + " refers to buffer view " + std::to_string(view_index) + ", which does not exist");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  if (count > 0) {
    bool fits = offset <= view.byteLength && count <= view.byteLength && stride <= view.byteLength &&
                (count - 1) * stride + element_size <= view.byteLength - offset;
    if (!fits)
      input_error(label + " runs past the end of buffer view " + std::to_string(view_index) + " (" +
                  std::to_string(count) + " elements of " + std::to_string(element_size) + " bytes, " +
                  std::to_string(stride) + " apart, from byte " + std::to_string(offset) + " of a " +
                  std::to_string(view.byteLength) + "-byte view): the file is corrupt; export it again");
  }
  return model.buffers[view.buffer].data.data() + view.byteOffset + offset;
}

void read_elements(const unsigned char* data, size_t count, size_t stride, const ElementLayout& layout,
                   int component_type, bool normalized, double* out) {
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < layout.components; ++c)
      out[i * layout.components + c] =
          read_component(data + i * stride + size_t(c) * layout.component_size, component_type, normalized);
}

void apply_sparse(const tinygltf::Model& model, const tinygltf::Accessor& accessor, const ElementLayout& layout,
                  const std::string& label, AccessorValues& out) {
  const auto& sparse = accessor.sparse;
  if (sparse.count < 0 || size_t(sparse.count) > accessor.count)
    input_error(label + " has " + std::to_string(sparse.count) + " sparse values for " +
                std::to_string(accessor.count) + " elements");
  size_t n = size_t(sparse.count);
  int index_type = sparse.indices.componentType;
  if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    input_error(label + " has sparse indices of invalid componentType " + std::to_string(index_type));
  size_t index_size = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(index_type)));
  const unsigned char* indices = checked_view_data(model, sparse.indices.bufferView, size_t(sparse.indices.byteOffset),
                                                   n, index_size, index_size, label + " (sparse indices)");
  const unsigned char* values =
      checked_view_data(model, sparse.values.bufferView, size_t(sparse.values.byteOffset), n, layout.element_size(),
                        layout.element_size(), label + " (sparse values)");
  std::vector<double> row(size_t(layout.components));
  for (size_t i = 0; i < n; ++i) {
    auto target = size_t(read_component(indices + i * index_size, index_type, false));
    if (target >= accessor.count)
      input_error(label + ": sparse index " + std::to_string(i) + " (value " + std::to_string(target) +
                  ") is out of range: the accessor has " + std::to_string(accessor.count) + " elements");
    read_elements(values + i * layout.element_size(), 1, layout.element_size(), layout, accessor.componentType,
                  accessor.normalized, row.data());
    std::copy(row.begin(), row.end(), out.values.begin() + std::ptrdiff_t(target * layout.components));
  }
}

// `label` names the user of the accessor, e.g. "FILE: mesh 0 'fox' primitive 0"; `role` the
// attribute ("POSITION").
AccessorValues read_accessor(const tinygltf::Model& model, int index, const std::string& label,
                             const std::string& role) {
  std::string name = label + ": accessor " + std::to_string(index) + " (" + role + ")";
  if (index < 0 || size_t(index) >= model.accessors.size())
    input_error(name + " does not exist: the file has " + std::to_string(model.accessors.size()) + " accessors");
  const tinygltf::Accessor& accessor = model.accessors[index];
  ElementLayout layout = element_layout(accessor, name);

  AccessorValues out;
  out.count = accessor.count;
  out.components = layout.components;
  if (accessor.bufferView >= 0) {
    size_t stride = layout.element_size();
    if (size_t(accessor.bufferView) < model.bufferViews.size() && model.bufferViews[accessor.bufferView].byteStride)
      stride = model.bufferViews[accessor.bufferView].byteStride;
    if (stride < layout.element_size())
      input_error(name + " has elements of " + std::to_string(layout.element_size()) +
                  " bytes but its buffer view's byteStride is only " + std::to_string(stride));
    const unsigned char* data = checked_view_data(model, accessor.bufferView, accessor.byteOffset, accessor.count,
                                                  stride, layout.element_size(), name);
    out.values.resize(accessor.count * size_t(layout.components));
    read_elements(data, accessor.count, stride, layout, accessor.componentType, accessor.normalized, out.values.data());
  } else {
    // Spec: no bufferView means zeros. Such elements cost the file nothing, so a tiny upload could claim
    // billions; they are read only as far as the file's buffers could have held them.
    size_t buffer_bytes = 0;
    for (const tinygltf::Buffer& b : model.buffers) buffer_bytes += b.data.size();
    if (accessor.count > buffer_bytes / layout.element_size())
      input_error(name + " has no buffer view (all zeros) but claims " + std::to_string(accessor.count) +
                  " elements, more than the file's " + std::to_string(buffer_bytes) +
                  " buffer bytes could hold; the file is corrupt, export it again");
    out.values.assign(accessor.count * size_t(layout.components), 0.0);
  }
  if (accessor.sparse.isSparse) apply_sparse(model, accessor, layout, name, out);
  return out;
}

void require_type(const tinygltf::Model& model, int index, int type, const std::vector<int>& component_types,
                  const std::string& label, const std::string& role, const std::string& expected) {
  const tinygltf::Accessor& accessor = model.accessors[index];
  bool ok = accessor.type == type &&
            std::find(component_types.begin(), component_types.end(), accessor.componentType) != component_types.end();
  if (!ok)
    input_error(label + ": accessor " + std::to_string(index) + " (" + role + ") must be " + expected +
                " (it has type " + std::to_string(accessor.type) + ", componentType " +
                std::to_string(accessor.componentType) + ")");
}

// ---------------------------------------------------------------------------------------------
// Node hierarchy

std::vector<int> build_node_parents(const std::string& path, const tinygltf::Model& model) {
  const int n = int(model.nodes.size());
  std::vector<int> parent(size_t(n), -1);
  for (int p = 0; p < n; ++p) {
    for (int c : model.nodes[p].children) {
      std::string label = path + ": node " + std::to_string(p) + quoted_name(model.nodes[p].name);
      if (c < 0 || c >= n) input_error(label + " has child " + std::to_string(c) + ", which does not exist");
      if (c == p) input_error(label + " is its own child");
      if (parent[c] != -1)
        input_error(path + ": node " + std::to_string(c) + quoted_name(model.nodes[c].name) +
                    " has two parents (nodes " + std::to_string(parent[c]) + " and " + std::to_string(p) +
                    "): a glTF node hierarchy must be a tree");
      parent[c] = p;
    }
  }
  // With one parent per node, a cycle is a chain that never reaches a root.
  std::vector<char> reaches_root(size_t(n), 0);
  for (int start = 0; start < n; ++start) {
    std::vector<int> chain;
    int node = start;
    while (node != -1 && !reaches_root[node]) {
      if (int(chain.size()) > n)
        input_error(path + ": the node hierarchy has a cycle through node " + std::to_string(start) +
                    quoted_name(model.nodes[start].name) + ": a glTF node hierarchy must be a tree");
      chain.push_back(node);
      node = parent[node];
    }
    for (int c : chain) reaches_root[c] = 1;
  }
  return parent;
}

glm::dmat4 quaternion_matrix(double x, double y, double z, double w) {
  double len = std::sqrt(x * x + y * y + z * z + w * w);
  if (len > 0) x /= len, y /= len, z /= len, w /= len;
  glm::dmat4 m(1.0);  // m[column][row]
  m[0][0] = 1 - 2 * (y * y + z * z), m[1][0] = 2 * (x * y - z * w), m[2][0] = 2 * (x * z + y * w);
  m[0][1] = 2 * (x * y + z * w), m[1][1] = 1 - 2 * (x * x + z * z), m[2][1] = 2 * (y * z - x * w);
  m[0][2] = 2 * (x * z - y * w), m[1][2] = 2 * (y * z + x * w), m[2][2] = 1 - 2 * (x * x + y * y);
  return m;
}

glm::dmat4 column_major_mat4(const double* v) {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = v[c * 4 + r];
  return m;
}

// ---------------------------------------------------------------------------------------------
// Skins

// Every joint's tip nodes: child nodes that are not joints of the skin, draw nothing (no mesh) and have no
// joint of the skin below them (a helper node between two joints is not a tip).
void add_tip_nodes(const tinygltf::Model& model, const std::vector<int>& node_parent,
                   const std::map<int, int>& joint_of_node, Skin& skin) {
  std::vector<char> above_joint(model.nodes.size(), 0);  // a joint of the skin lies below this node
  for (const auto& [node, j] : joint_of_node)
    for (int a = node_parent[node]; a != -1 && !above_joint[a]; a = node_parent[a]) above_joint[a] = 1;
  for (SkinJoint& joint : skin.joints)
    for (int c : model.nodes[joint.node].children) {
      const tinygltf::Node& child = model.nodes[c];
      if (joint_of_node.count(c) || above_joint[c] || child.mesh >= 0) continue;
      joint.tips.push_back({c, child.name.empty() ? "node" + std::to_string(c) : child.name, node_local_matrix(child)});
    }
}

// The deepest node that is every joint or an ancestor of every joint, or -1 when the joints have no common root.
int common_root(const tinygltf::Skin& skin, const std::vector<int>& node_parent) {
  std::vector<int> chain;  // the first joint and its ancestors, nearest first
  for (int a = skin.joints[0]; a != -1; a = node_parent[a]) chain.push_back(a);
  size_t keep = 0;  // the deepest chain entry that is still an ancestor-or-self of every joint seen
  for (int j : skin.joints) {
    size_t k = keep;
    for (;; ++k) {
      if (k == chain.size()) return -1;
      bool above = false;
      for (int a = j; a != -1 && !above; a = node_parent[a]) above = a == chain[k];
      if (above) break;
    }
    keep = k;
  }
  return chain[keep];
}

// A skin whose `skeleton` is not a common root of its joints is invalid glTF (SKIN_SKELETON_INVALID; FBX2glTF
// writes the armature's first bone while IK controllers sit beside it). Mended in the model, so that it is
// written back mended: the deepest common root of the joints, or no skeleton when there is none.
void mend_skeletons(const std::string& path, tinygltf::Model& model, const std::vector<int>& node_parent,
                    std::vector<std::string>& warnings) {
  for (size_t s = 0; s < model.skins.size(); ++s) {
    tinygltf::Skin& skin = model.skins[s];
    if (skin.skeleton < 0 || skin.joints.empty() || size_t(skin.skeleton) >= model.nodes.size()) continue;
    bool ok = true;
    for (int j : skin.joints) {
      bool below = false;
      for (int a = j; a != -1 && !below; a = node_parent[a]) below = a == skin.skeleton;
      ok &= below;
    }
    if (ok) continue;
    const int root = common_root(skin, node_parent);
    const std::string was = "node " + std::to_string(skin.skeleton) + quoted_name(model.nodes[skin.skeleton].name);
    warnings.push_back(path + ": skin " + std::to_string(s) + quoted_name(skin.name) + ": its skeleton " + was +
                       " is not a common root of its joints; written as " +
                       (root >= 0 ? "node " + std::to_string(root) + quoted_name(model.nodes[root].name)
                                  : std::string("no skeleton (the joints have no common root)")));
    skin.skeleton = root;
  }
}

std::vector<Skin> decode_skins(const std::string& path, const tinygltf::Model& model,
                               const std::vector<int>& node_parent, const std::vector<glm::dmat4>& world) {
  std::vector<Skin> skins;
  for (size_t s = 0; s < model.skins.size(); ++s) {
    const tinygltf::Skin& gskin = model.skins[s];
    std::string label = path + ": skin " + std::to_string(s) + quoted_name(gskin.name);
    if (gskin.joints.empty()) input_error(label + " has no joints");
    if (gskin.joints.size() > kMaxSkinJoints)
      input_error(label + " has " + std::to_string(gskin.joints.size()) + " joints; aiw binds at most " +
                  std::to_string(kMaxSkinJoints) + " per skin: remove helper joints or split the skin");
    Skin skin;
    skin.index = int(s);
    skin.name = gskin.name;
    std::map<int, int> joint_of_node;
    for (size_t j = 0; j < gskin.joints.size(); ++j) {
      int node = gskin.joints[j];
      if (node < 0 || size_t(node) >= model.nodes.size())
        input_error(label + ": joint " + std::to_string(j) + " is node " + std::to_string(node) +
                    ", which does not exist");
      if (!joint_of_node.emplace(node, int(j)).second)
        input_error(label + ": node " + std::to_string(node) + " is listed twice in its joints");
      SkinJoint joint;
      joint.node = node;
      joint.name = model.nodes[node].name.empty() ? "node" + std::to_string(node) : model.nodes[node].name;
      joint.rest_world = world[node];
      skin.joints.push_back(joint);
    }
    skin.skeleton = gskin.skeleton;
    add_tip_nodes(model, node_parent, joint_of_node, skin);
    for (SkinJoint& joint : skin.joints) {
      for (int a = node_parent[joint.node]; a != -1; a = node_parent[a]) {
        auto it = joint_of_node.find(a);
        if (it != joint_of_node.end()) {
          joint.parent = it->second;
          break;
        }
      }
    }
    if (gskin.inverseBindMatrices >= 0) {
      AccessorValues ibm = read_accessor(model, gskin.inverseBindMatrices, label, "inverseBindMatrices");
      require_type(model, gskin.inverseBindMatrices, TINYGLTF_TYPE_MAT4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, label,
                   "inverseBindMatrices", "MAT4 of FLOAT");
      if (ibm.count < skin.joints.size())
        input_error(label + ": accessor " + std::to_string(gskin.inverseBindMatrices) + " (inverseBindMatrices) has " +
                    std::to_string(ibm.count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
      for (size_t j = 0; j < skin.joints.size(); ++j)
        skin.joints[j].inverse_bind = column_major_mat4(&ibm.values[j * 16]);
    }
    skins.push_back(std::move(skin));
  }
  return skins;
}

// ---------------------------------------------------------------------------------------------
// Primitives

int attribute(const tinygltf::Primitive& primitive, const std::string& name) {
  auto it = primitive.attributes.find(name);
  return it == primitive.attributes.end() ? -1 : it->second;
}

std::vector<glm::vec3> decode_positions(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                        const std::string& label) {
  int index = attribute(primitive, "POSITION");
  if (index < 0) input_error(label + " has no POSITION attribute");
  AccessorValues values = read_accessor(model, index, label, "POSITION");
  require_type(model, index, TINYGLTF_TYPE_VEC3,
               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
               label, "POSITION", "VEC3 of FLOAT (or of integers, KHR_mesh_quantization)");
  std::vector<glm::vec3> positions(values.count);
  for (size_t v = 0; v < values.count; ++v) {
    positions[v] = glm::vec3(float(values.at(v, 0)), float(values.at(v, 1)), float(values.at(v, 2)));
    if (!std::isfinite(positions[v].x) || !std::isfinite(positions[v].y) || !std::isfinite(positions[v].z))
      input_error(label + ": vertex " + std::to_string(v) + " has a non-finite position (NaN or infinity); " +
                  "fix the mesh in a modelling tool and export it again");
  }
  return positions;
}

std::vector<uint32_t> decode_indices(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                     size_t vertex_count, const std::string& label) {
  std::vector<uint32_t> indices;
  if (primitive.indices < 0) {
    indices.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) indices[i] = uint32_t(i);
    return indices;
  }
  AccessorValues values = read_accessor(model, primitive.indices, label, "indices");
  require_type(model, primitive.indices, TINYGLTF_TYPE_SCALAR,
               {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
               label, "indices", "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  indices.resize(values.count);
  for (size_t i = 0; i < values.count; ++i) {
    double v = values.values[i];
    if (v >= double(vertex_count))
      input_error(label + ": index " + std::to_string(i) + " (value " + std::to_string(uint64_t(v)) +
                  ") is out of range: the primitive has " + std::to_string(vertex_count) +
                  " vertices; the file is corrupt, export it again");
    indices[i] = uint32_t(v);
  }
  return indices;
}

// TRIANGLES, TRIANGLE_STRIP (every other triangle flipped to keep the winding) and TRIANGLE_FAN.
std::vector<glm::uvec3> assemble_triangles(const std::vector<uint32_t>& idx, int mode) {
  std::vector<glm::uvec3> triangles;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < idx.size(); i += 3) triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < idx.size(); ++i) {
      if (i % 2 == 0)
        triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
      else
        triangles.emplace_back(idx[i], idx[i + 2], idx[i + 1]);
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 1; i + 1 < idx.size(); ++i) triangles.emplace_back(idx[i], idx[i + 1], idx[0]);
  }
  return triangles;
}

// Stored weight rows that were not usable as they are, over the whole file: reported in one warning.
struct WeightStats {
  size_t rows_off = 0, rows_zero = 0, rows_nonfinite = 0, rows_negative = 0, rows_bad_joint = 0, joints_cleared = 0;
  double min_sum = 1e300, max_sum = -1e300;
  size_t unusable() const { return rows_zero + rows_nonfinite + rows_negative + rows_bad_joint; }
};

struct InfluenceSet {
  AccessorValues joints, weights;
};

InfluenceSet read_influence_set(const tinygltf::Model& model, const tinygltf::Primitive& primitive, int set,
                                size_t vertex_count, const std::string& label) {
  std::string jname = "JOINTS_" + std::to_string(set), wname = "WEIGHTS_" + std::to_string(set);
  int j = attribute(primitive, jname), w = attribute(primitive, wname);
  if (j < 0 || w < 0)
    input_error(label + " has " + (j < 0 ? wname : jname) + " but no " + (j < 0 ? jname : wname) +
                ": joints and weights come in pairs");
  InfluenceSet out{read_accessor(model, j, label, jname), read_accessor(model, w, label, wname)};
  require_type(model, j, TINYGLTF_TYPE_VEC4,
               {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}, label, jname,
               "VEC4 of UNSIGNED_BYTE or UNSIGNED_SHORT");
  require_type(
      model, w, TINYGLTF_TYPE_VEC4,
      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
      label, wname, "VEC4 of FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT");
  for (const auto* values : {&out.joints, &out.weights})
    if (values->count != vertex_count)
      input_error(label + ": " + (values == &out.joints ? jname : wname) + " has " + std::to_string(values->count) +
                  " elements but POSITION has " + std::to_string(vertex_count));
  return out;
}

// One stored row: the usable joints and weights, or why it cannot be used (counted in `stats`). Returns
// whether the row is usable; an unusable row is left all zero.
bool decode_row(const std::vector<InfluenceSet>& sets, size_t v, size_t joint_count, SkinnedPrimitive& out,
                WeightStats& stats) {
  std::array<uint16_t, kMaxInfluences> joints{};
  std::array<float, kMaxInfluences> weights{};
  double sum = 0;
  bool nonfinite = false, negative = false, bad_joint = false;
  for (size_t s = 0; s < sets.size(); ++s)
    for (int c = 0; c < 4; ++c) {
      double joint = sets[s].joints.at(v, c), weight = sets[s].weights.at(v, c);
      nonfinite |= !std::isfinite(weight);
      negative |= weight < 0;
      if (joint >= double(joint_count)) {
        if (weight > 0) bad_joint = true;
        joint = 0;  // an out-of-range joint with no weight: harmless, cleared
        ++stats.joints_cleared;
      }
      joints[s * 4 + c] = uint16_t(joint);
      weights[s * 4 + c] = float(weight);
      sum += weight;
    }
  if (nonfinite || negative || bad_joint || sum == 0) {
    ++(nonfinite   ? stats.rows_nonfinite
       : negative  ? stats.rows_negative
       : bad_joint ? stats.rows_bad_joint
                   : stats.rows_zero);
    return false;
  }
  if (std::abs(sum - 1.0) > 1e-3) {
    ++stats.rows_off;
    stats.min_sum = std::min(stats.min_sum, sum);
    stats.max_sum = std::max(stats.max_sum, sum);
  }
  for (float& w : weights) w = float(w / sum);
  out.original_joints[v] = joints;
  out.original_weights[v] = weights;
  return true;
}

void decode_influences(const tinygltf::Model& model, const tinygltf::Primitive& primitive, size_t joint_count,
                       const std::string& label, SkinnedPrimitive& out, WeightStats& stats) {
  const size_t n = out.positions.size();
  if (attribute(primitive, "WEIGHTS_0") < 0 && attribute(primitive, "JOINTS_0") < 0) return;
  std::vector<InfluenceSet> sets{read_influence_set(model, primitive, 0, n, label)};
  if (attribute(primitive, "WEIGHTS_1") >= 0 || attribute(primitive, "JOINTS_1") >= 0)
    sets.push_back(read_influence_set(model, primitive, 1, n, label));
  out.original_influences = int(sets.size()) * 4;
  out.original_joints.assign(n, {});
  out.original_weights.assign(n, {});
  out.original_valid.assign(n, 0);
  for (size_t v = 0; v < n; ++v) out.original_valid[v] = decode_row(sets, v, joint_count, out, stats) ? 1 : 0;
}

int primitive_mode(const tinygltf::Primitive& primitive) {
  return primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
}

SkinnedPrimitive decode_primitive(const GltfDocument& doc, int mesh, int prim, int node, int skin, WeightStats& stats) {
  const tinygltf::Model& model = doc.model;
  const tinygltf::Primitive& primitive = model.meshes[mesh].primitives[prim];
  std::string label = doc.path + ": " + mesh_label(model, mesh, prim);
  SkinnedPrimitive out;
  out.mesh = mesh, out.primitive = prim, out.node = node, out.skin = skin;
  out.positions = decode_positions(model, primitive, label);
  std::vector<uint32_t> indices = decode_indices(model, primitive, out.positions.size(), label);
  int mode = primitive_mode(primitive);
  if (mode > TINYGLTF_MODE_TRIANGLE_FAN) input_error(label + " has an invalid mode " + std::to_string(mode));
  out.triangles = assemble_triangles(indices, mode);
  decode_influences(model, primitive, doc.skins[skin].joints.size(), label, out, stats);
  return out;
}

void add_primitive_warnings(GltfDocument& doc) {
  for (const SkinnedPrimitive& p : doc.primitives) {
    int mode = primitive_mode(doc.model.meshes[p.mesh].primitives[p.primitive]);
    std::string label = doc.path + ": " + mesh_label(doc.model, p.mesh, p.primitive);
    if (mode < TINYGLTF_MODE_TRIANGLES)
      doc.warnings.push_back(label + " draws points or lines (mode " + std::to_string(mode) +
                             "): it has no triangles, its vertices are still weighted");
    else if (p.triangles.empty())
      doc.warnings.push_back(label + " has no triangles");
  }
}

// All that was wrong with the stored weights, in one warning: they are replaced by a bind, so they never stop one.
void add_weight_warnings(GltfDocument& doc, const WeightStats& stats) {
  std::vector<std::string> parts;
  auto count = [&](size_t n, const std::string& what) {
    if (n > 0) parts.push_back(std::to_string(n) + " " + what);
  };
  count(stats.rows_nonfinite, "with a NaN or infinite weight");
  count(stats.rows_negative, "with a negative weight");
  count(stats.rows_bad_joint, "weighting a joint outside their skin");
  count(stats.rows_zero, "with all weights zero");
  if (stats.rows_off > 0) {
    std::ostringstream s;
    s << stats.rows_off << " summing to " << stats.min_sum << ".." << stats.max_sum << " instead of 1 (normalised)";
    parts.push_back(s.str());
  }
  if (!parts.empty()) {
    std::string text = doc.path + ": stored weights: ";
    for (size_t i = 0; i < parts.size(); ++i) text += (i ? ", " : "") + parts[i];
    text += " vertices";
    if (stats.unusable() > 0)
      text += "; the " + std::to_string(stats.unusable()) +
              " unusable rows are read as unweighted (a bind replaces "
              "every weight; compare skips them in a reference)";
    doc.warnings.push_back(text);
  }
  if (stats.joints_cleared > 0)
    doc.warnings.push_back(doc.path + ": " + std::to_string(stats.joints_cleared) +
                           " zero-weight influences named a joint outside their skin; read as joint 0");
}

size_t accessor_count(const tinygltf::Model& model, int index) {
  return index >= 0 && size_t(index) < model.accessors.size() ? model.accessors[index].count : 0;
}

// Adds a primitive's vertices and indices to the file's totals, and refuses the file before decoding
// once they pass kMaxSkinnedVertices (and 3x that for indices).
void count_primitive_elements(const GltfDocument& doc, int mesh, int prim, size_t& vertices, size_t& indices) {
  const tinygltf::Primitive& primitive = doc.model.meshes[mesh].primitives[prim];
  vertices += accessor_count(doc.model, attribute(primitive, "POSITION"));
  indices += accessor_count(doc.model, primitive.indices);
  if (vertices > kMaxSkinnedVertices || indices > 3 * kMaxSkinnedVertices)
    input_error(doc.path + ": " + mesh_label(doc.model, mesh, prim) + ": the skinned primitives up to here have " +
                std::to_string(vertices) + " vertices and " + std::to_string(indices) + " indices together (a " +
                "primitive sharing another's accessor counts again); aiw binds at most " +
                std::to_string(kMaxSkinnedVertices) + " vertices per file: decimate the mesh or split the file");
}

void collect_primitives(GltfDocument& doc) {
  const tinygltf::Model& model = doc.model;
  std::map<int, int> skin_of_mesh, node_of_mesh;  // mesh -> (skin, first node with that skin)
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0 || node.skin < 0) continue;
    std::string label = doc.path + ": node " + std::to_string(n) + quoted_name(node.name);
    if (size_t(node.mesh) >= model.meshes.size())
      input_error(label + " uses mesh " + std::to_string(node.mesh) + ", which does not exist");
    if (size_t(node.skin) >= model.skins.size())
      input_error(label + " uses skin " + std::to_string(node.skin) + ", which does not exist");
    auto [it, added] = skin_of_mesh.emplace(node.mesh, node.skin);
    if (added)
      node_of_mesh[node.mesh] = int(n);
    else if (it->second != node.skin)
      input_error(doc.path + ": mesh " + std::to_string(node.mesh) + quoted_name(model.meshes[node.mesh].name) +
                  " is skinned by node " + std::to_string(node_of_mesh[node.mesh]) + " with skin " +
                  std::to_string(it->second) + " and by node " + std::to_string(n) + " with skin " +
                  std::to_string(node.skin) +
                  ": aiw writes one set of weights per mesh; give each node its own copy of the mesh");
  }
  if (skin_of_mesh.empty())
    input_error(doc.path + " has no skinned mesh (no node with both mesh and skin): aiw binds weights to an " +
                "existing skeleton; rig it first");
  size_t vertices = 0, indices = 0;  // all counted before anything is decoded
  for (auto [mesh, skin] : skin_of_mesh)
    for (size_t p = 0; p < model.meshes[mesh].primitives.size(); ++p)
      count_primitive_elements(doc, mesh, int(p), vertices, indices);
  WeightStats stats;
  for (auto [mesh, skin] : skin_of_mesh)  // std::map: in mesh order
    for (size_t p = 0; p < model.meshes[mesh].primitives.size(); ++p)
      doc.primitives.push_back(decode_primitive(doc, mesh, int(p), node_of_mesh[mesh], skin, stats));
  add_primitive_warnings(doc);
  add_weight_warnings(doc, stats);
}

}  // namespace

size_t SkinnedPrimitive::invalid_original_rows() const {
  return size_t(std::count(original_valid.begin(), original_valid.end(), uint8_t(0)));
}

std::vector<double> read_accessor_values(const tinygltf::Model& model, int index, const std::string& label,
                                         int& components) {
  AccessorValues v = read_accessor(model, index, label, "data");
  components = v.components;
  return std::move(v.values);
}

glm::dmat4 node_local_matrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) return column_major_mat4(node.matrix.data());
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (node.translation.size() == 3)
    t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  if (node.rotation.size() == 4)
    r = quaternion_matrix(node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]);
  if (node.scale.size() == 3) s[0][0] = node.scale[0], s[1][1] = node.scale[1], s[2][2] = node.scale[2];
  return t * r * s;
}

std::vector<glm::dmat4> node_world_matrices(const GltfDocument& doc, const std::vector<glm::dmat4>& local) {
  const size_t n = local.size();
  if (doc.node_parent.size() != n)
    fail(ErrorKind::Internal, "node_world_matrices: " + std::to_string(n) + " local matrices for " +
                                  std::to_string(doc.node_parent.size()) + " nodes");
  std::vector<glm::dmat4> world(n);
  std::vector<char> done(n, 0);
  for (size_t start = 0; start < n; ++start) {
    std::vector<int> chain;  // start and its ancestors not yet computed, nearest first
    for (int node = int(start); node != -1 && !done[node]; node = doc.node_parent[node]) {
      if (chain.size() > n) fail(ErrorKind::Internal, "node_world_matrices: the node hierarchy has a cycle");
      chain.push_back(node);
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      int parent = doc.node_parent[*it];
      world[*it] = parent == -1 ? local[*it] : world[parent] * local[*it];
      done[*it] = 1;
    }
  }
  return world;
}

namespace {

GltfDocument decode_document(const std::string& path, tinygltf::Model model, std::vector<std::string> warnings) {
  GltfDocument doc;
  doc.path = path;
  doc.model = std::move(model);
  doc.warnings = std::move(warnings);
  check_extensions(path, doc.model);
  check_buffer_views(path, doc.model);
  if (doc.model.skins.empty())
    input_error(path + " has no skinned mesh (no node with both mesh and skin): aiw binds weights to an " +
                "existing skeleton; rig it first");
  doc.node_parent = build_node_parents(path, doc.model);
  std::vector<glm::dmat4> local;
  for (const tinygltf::Node& node : doc.model.nodes) local.push_back(node_local_matrix(node));
  doc.skins = decode_skins(path, doc.model, doc.node_parent, node_world_matrices(doc, local));
  mend_skeletons(path, doc.model, doc.node_parent, doc.warnings);
  for (Skin& skin : doc.skins) skin.skeleton = doc.model.skins[size_t(skin.index)].skeleton;
  collect_primitives(doc);
  return doc;
}

}  // namespace

GltfDocument load_gltf(const std::string& path) {
  std::vector<std::string> warnings;
  const std::vector<unsigned char> bytes = read_file_bytes(path);
  tinygltf::Model model = parse_model(path, bytes, std::filesystem::path(path).parent_path().string(), true, warnings);
  return decode_document(path, std::move(model), std::move(warnings));
}

GltfDocument load_gltf_bytes(const std::string& bytes, const std::string& label) {
  if (bytes.empty()) input_error(label + " is empty: upload a .glb (or a self-contained .gltf)");
  std::vector<std::string> warnings;
  const std::vector<unsigned char> data(bytes.begin(), bytes.end());  // tinygltf and the header check read these
  tinygltf::Model model = parse_model(label, data, "", false, warnings);
  return decode_document(label, std::move(model), std::move(warnings));
}

}  // namespace aiw
