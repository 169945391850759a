// save_gltf: writes a loaded glTF back with new JOINTS_n/WEIGHTS_n on every skinned primitive and
// everything else kept. Steps: replace the influence attributes with new accessors, drop the accessors
// and buffer views that only the old influences used (renumbering every reference), move images that
// were not in a buffer view into one (same bytes), pack every buffer view into a single buffer (the
// .glb binary chunk, or `<outstem>.bin` next to a .gltf), and write the file(s) atomically.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/gltf_io.hpp"

namespace aiw {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void output_error(const std::string& message) { fail(ErrorKind::Output, message); }

// ---------------------------------------------------------------------------------------------
// Checking the request

void check_influences(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences) {
  if (influences.size() != doc.primitives.size())
    fail(ErrorKind::Internal, "save_gltf: " + std::to_string(influences.size()) + " influence sets for " +
                                  std::to_string(doc.primitives.size()) + " skinned primitives");
  for (size_t i = 0; i < influences.size(); ++i) {
    const PrimitiveInfluences& in = influences[i];
    const SkinnedPrimitive& prim = doc.primitives[i];
    std::string label = "save_gltf: primitive " + std::to_string(i) + " (mesh " + std::to_string(prim.mesh) +
                        " primitive " + std::to_string(prim.primitive) + ")";
    if (in.k != 4 && in.k != 8) fail(ErrorKind::Internal, label + ": k must be 4 or 8, not " + std::to_string(in.k));
    if (in.joints.size() != prim.positions.size() || in.weights.size() != prim.positions.size())
      fail(ErrorKind::Internal, label + ": influences for " + std::to_string(in.joints.size()) + "/" +
                                    std::to_string(in.weights.size()) + " vertices, the primitive has " +
                                    std::to_string(prim.positions.size()));
    size_t joint_count = doc.skins[prim.skin].joints.size();
    for (size_t v = 0; v < in.joints.size(); ++v) {
      for (int s = 0; s < kMaxInfluences; ++s) {
        float w = in.weights[v][s];
        bool bad = !std::isfinite(w) || w < 0 || (s >= in.k && w != 0) || (s < in.k && in.joints[v][s] >= joint_count);
        if (bad)
          fail(ErrorKind::Internal, label + ": vertex " + std::to_string(v) + " slot " + std::to_string(s) +
                                        " has joint " + std::to_string(in.joints[v][s]) + " weight " +
                                        std::to_string(w) + " (skin has " + std::to_string(joint_count) + " joints)");
      }
    }
  }
}

bool ends_with_ci(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool output_is_glb(const std::string& out_path) {
  if (ends_with_ci(out_path, ".glb")) return true;
  if (ends_with_ci(out_path, ".gltf")) return false;
  output_error("cannot write " + out_path + ": the output must end in .glb or .gltf");
}

void check_output_folder(const std::string& out_path) {
  fs::path folder = fs::path(out_path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    output_error("cannot write " + out_path + ": folder " + folder.string() + " does not exist; create it first");
  if (fs::is_directory(out_path, ec)) output_error("cannot write " + out_path + ": it is a folder");
}

// ---------------------------------------------------------------------------------------------
// New data. Each new buffer view gets its own temporary buffer; pack_buffers merges them all.

int add_buffer_view(tinygltf::Model& model, std::vector<unsigned char> bytes, int target) {
  tinygltf::Buffer buffer;
  buffer.data = std::move(bytes);
  model.buffers.push_back(std::move(buffer));
  tinygltf::BufferView view;
  view.buffer = int(model.buffers.size()) - 1;
  view.byteLength = model.buffers.back().data.size();
  view.target = target;
  model.bufferViews.push_back(view);
  return int(model.bufferViews.size()) - 1;
}

template <class T>
std::vector<unsigned char> as_bytes(const std::vector<T>& values) {
  std::vector<unsigned char> bytes(values.size() * sizeof(T));
  if (!bytes.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

int add_vec4_accessor(tinygltf::Model& model, std::vector<unsigned char> bytes, int component_type, size_t count) {
  tinygltf::Accessor accessor;
  accessor.bufferView = add_buffer_view(model, std::move(bytes), TINYGLTF_TARGET_ARRAY_BUFFER);
  accessor.componentType = component_type;
  accessor.type = TINYGLTF_TYPE_VEC4;
  accessor.count = count;
  model.accessors.push_back(accessor);
  return int(model.accessors.size()) - 1;
}

// Slots [first, first+4) of every vertex as one JOINTS accessor (UNSIGNED_BYTE when every joint fits).
int add_joints(tinygltf::Model& model, const PrimitiveInfluences& in, int first, bool wide) {
  std::vector<uint16_t> wide_values;
  std::vector<uint8_t> narrow_values;
  for (const auto& row : in.joints)
    for (int s = first; s < first + 4; ++s) {
      if (wide)
        wide_values.push_back(row[s]);
      else
        narrow_values.push_back(uint8_t(row[s]));
    }
  return wide
             ? add_vec4_accessor(model, as_bytes(wide_values), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, in.joints.size())
             : add_vec4_accessor(model, as_bytes(narrow_values), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                 in.joints.size());
}

int add_weights(tinygltf::Model& model, const PrimitiveInfluences& in, int first) {
  std::vector<float> values;
  for (const auto& row : in.weights)
    for (int s = first; s < first + 4; ++s) values.push_back(row[s]);
  return add_vec4_accessor(model, as_bytes(values), TINYGLTF_COMPONENT_TYPE_FLOAT, in.weights.size());
}

bool is_influence_attribute(const std::string& name) {
  return name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0;
}

void set_influence_attributes(tinygltf::Model& model, const SkinnedPrimitive& prim, const PrimitiveInfluences& in) {
  bool wide = false;
  for (const auto& row : in.joints)
    for (int s = 0; s < in.k; ++s) wide = wide || row[s] > 255;
  std::map<std::string, int> attributes;
  for (const auto& [name, accessor] : model.meshes[prim.mesh].primitives[prim.primitive].attributes)
    if (!is_influence_attribute(name)) attributes[name] = accessor;
  for (int set = 0; set < in.k / 4; ++set) {
    attributes["JOINTS_" + std::to_string(set)] = add_joints(model, in, set * 4, wide);
    attributes["WEIGHTS_" + std::to_string(set)] = add_weights(model, in, set * 4);
  }
  model.meshes[prim.mesh].primitives[prim.primitive].attributes = std::move(attributes);
}

// ---------------------------------------------------------------------------------------------
// References to accessors and buffer views, visited as mutable ints (to collect or renumber them).

void visit_instancing_refs(tinygltf::Node& node, const std::function<void(int&)>& f) {
  auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
  if (ext == node.extensions.end() || !ext->second.IsObject() || !ext->second.Has("attributes")) return;
  tinygltf::Value::Object object = ext->second.Get<tinygltf::Value::Object>();
  tinygltf::Value::Object attributes = object["attributes"].Get<tinygltf::Value::Object>();
  for (auto& [name, value] : attributes) {
    int index = value.GetNumberAsInt();
    f(index);
    value = tinygltf::Value(index);
  }
  object["attributes"] = tinygltf::Value(attributes);
  ext->second = tinygltf::Value(object);
}

void visit_accessor_refs(tinygltf::Model& model, const std::function<void(int&)>& f) {
  auto maybe = [&](int& index) {
    if (index >= 0) f(index);
  };
  for (auto& mesh : model.meshes)
    for (auto& primitive : mesh.primitives) {
      for (auto& [name, index] : primitive.attributes) f(index);
      maybe(primitive.indices);
      for (auto& target : primitive.targets)
        for (auto& [name, index] : target) f(index);
    }
  for (auto& skin : model.skins) maybe(skin.inverseBindMatrices);
  for (auto& animation : model.animations)
    for (auto& sampler : animation.samplers) f(sampler.input), f(sampler.output);
  for (auto& node : model.nodes) visit_instancing_refs(node, f);
}

void visit_view_refs(tinygltf::Model& model, const std::function<void(int&)>& f) {
  auto maybe = [&](int& index) {
    if (index >= 0) f(index);
  };
  for (auto& accessor : model.accessors) {
    maybe(accessor.bufferView);
    if (accessor.sparse.isSparse) f(accessor.sparse.indices.bufferView), f(accessor.sparse.values.bufferView);
  }
  for (auto& image : model.images) maybe(image.bufferView);
}

using Visitor = void (*)(tinygltf::Model&, const std::function<void(int&)>&);

std::set<int> referenced(tinygltf::Model& model, Visitor visit) {
  std::set<int> out;
  visit(model, [&](int& index) { out.insert(index); });
  return out;
}

// Removes the objects (accessors or buffer views) that were referenced before the influences were
// replaced and are not any more, and renumbers the references to the rest.
template <class T>
void remove_dropped(tinygltf::Model& model, std::vector<T>& objects, const std::set<int>& before, Visitor visit) {
  std::set<int> after = referenced(model, visit);
  std::vector<int> new_index(objects.size(), -1);
  std::vector<T> kept;
  for (size_t i = 0; i < objects.size(); ++i) {
    bool dropped = before.count(int(i)) && !after.count(int(i));
    if (dropped) continue;
    new_index[i] = int(kept.size());
    kept.push_back(std::move(objects[i]));
  }
  objects = std::move(kept);
  visit(model, [&](int& index) {
    if (index >= 0 && size_t(index) < new_index.size()) index = new_index[index];
  });
}

// ---------------------------------------------------------------------------------------------
// Images and buffers

std::string image_mime_type(const tinygltf::Image& image) {
  if (!image.mimeType.empty()) return image.mimeType;
  const auto& b = image.image;
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG", 4) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return "image/webp";
  if (b.size() >= 12 && std::memcmp(b.data(), "\xABKTX 20\xBB", 8) == 0) return "image/ktx2";
  return "";
}

// Images read from a data URI or an external file (the loader kept their encoded bytes) move into a
// buffer view, so the output is self-contained; the bytes are unchanged.
void embed_loose_images(tinygltf::Model& model) {
  for (auto& image : model.images) {
    if (image.bufferView >= 0 || image.image.empty()) continue;
    std::string mime = image_mime_type(image);
    if (mime.empty()) continue;  // unknown format: keep its uri as it was
    image.mimeType = mime;
    image.bufferView = add_buffer_view(model, image.image, 0);
    image.uri.clear();
  }
}

// Copies every buffer view into one buffer, each at an offset with the same remainder mod 4 as before
// (so every accessor stays aligned). Keeps buffer 0's name and extras.
void pack_buffers(tinygltf::Model& model, const std::string& uri) {
  tinygltf::Buffer packed;
  if (!model.buffers.empty()) {
    packed.name = model.buffers[0].name;
    packed.extras = model.buffers[0].extras;
    packed.extensions = model.buffers[0].extensions;
  }
  for (auto& view : model.bufferViews) {
    const std::vector<unsigned char>& source = model.buffers[view.buffer].data;
    while (packed.data.size() % 4 != view.byteOffset % 4) packed.data.push_back(0);
    size_t offset = packed.data.size();
    auto first = source.begin() + std::ptrdiff_t(view.byteOffset);
    packed.data.insert(packed.data.end(), first, first + std::ptrdiff_t(view.byteLength));
    view.buffer = 0;
    view.byteOffset = offset;
  }
  while (packed.data.size() % 4 != 0) packed.data.push_back(0);
  packed.uri = uri;
  model.buffers.clear();
  if (!model.bufferViews.empty()) model.buffers.push_back(std::move(packed));
}

// ---------------------------------------------------------------------------------------------
// Serialising and writing

std::string serialize(const tinygltf::Model& model, bool glb) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(nullptr, nullptr);  // images keep their uri or bufferView as they are
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, !glb, glb)) output_error("tinygltf could not serialise the model");
  return out.str();
}

// A .gltf whose buffer 0 lives in `bin_uri`: tinygltf's stream writer would embed it as a data URI,
// so serialise with the buffer empty and set uri and byteLength afterwards.
std::string serialize_gltf_with_external_bin(tinygltf::Model& model, const std::string& bin_uri,
                                             std::vector<unsigned char>& bin) {
  if (model.buffers.empty()) return serialize(model, false);
  bin = std::move(model.buffers[0].data);
  model.buffers[0].data.clear();
  nlohmann::json json = nlohmann::json::parse(serialize(model, false));
  json["buffers"][0]["uri"] = bin_uri;
  json["buffers"][0]["byteLength"] = bin.size();
  return json.dump(2);
}

bool write_all(int fd, const char* p, size_t size) {
  while (size > 0) {
    ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= size_t(n);
  }
  return true;
}

// A file name as a relative URI: everything but unreserved characters percent-encoded.
std::string uri_encode(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~')
      out += char(c);
    else
      out += '%', out += hex[c >> 4], out += hex[c & 15];
  }
  return out;
}

// A file written next to its final path and renamed over it on commit(); removed if never committed.
class StagedFile {
 public:
  StagedFile(const std::string& path, const void* data, size_t size)
      : path_(path), temp_(path + ".tmp-" + std::to_string(::getpid())) {
    int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) output_error("cannot write " + path_ + ": " + std::strerror(errno));
    bool ok = write_all(fd, static_cast<const char*>(data), size) && ::fsync(fd) == 0;
    int error = ok ? 0 : errno;
    if (::close(fd) != 0 && ok) ok = false, error = errno;
    if (!ok) {
      ::unlink(temp_.c_str());
      output_error("cannot write " + path_ + ": " + std::strerror(error));
    }
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() {
    if (!committed_) ::unlink(temp_.c_str());
  }
  void commit() {
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) output_error("cannot write " + path_ + ": renaming " + temp_ + " over it failed: " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

void append_generator(tinygltf::Model& model) {
  std::string& g = model.asset.generator;
  const std::string tag = "aiw";
  if (g.empty())
    g = tag;
  else if (g.size() < tag.size() || g.compare(g.size() - tag.size(), tag.size(), tag) != 0)
    g += " + " + tag;
}

}  // namespace

namespace {

// The document with new influences, ready to serialize: dropped accessors and views removed, loose
// images embedded, the generator noted.
tinygltf::Model bound_model(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences) {
  check_influences(doc, influences);
  tinygltf::Model model = doc.model;
  std::set<int> accessors_before = referenced(model, &visit_accessor_refs);
  std::set<int> views_before = referenced(model, &visit_view_refs);
  for (size_t i = 0; i < doc.primitives.size(); ++i) set_influence_attributes(model, doc.primitives[i], influences[i]);
  remove_dropped(model, model.accessors, accessors_before, &visit_accessor_refs);
  remove_dropped(model, model.bufferViews, views_before, &visit_view_refs);
  embed_loose_images(model);
  append_generator(model);
  return model;
}

}  // namespace

std::string encode_glb(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences) {
  tinygltf::Model model = bound_model(doc, influences);
  pack_buffers(model, "");
  return serialize(model, true);
}

void save_gltf(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences,
               const std::string& out_path) {
  check_influences(doc, influences);
  const bool glb = output_is_glb(out_path);
  check_output_folder(out_path);
  if (glb) {
    const std::string bytes = encode_glb(doc, influences);
    StagedFile file(out_path, bytes.data(), bytes.size());
    file.commit();
    return;
  }
  tinygltf::Model model = bound_model(doc, influences);
  fs::path bin_path = fs::path(out_path).replace_extension(".bin");
  std::string bin_uri = uri_encode(bin_path.filename().string());
  pack_buffers(model, bin_uri);
  std::vector<unsigned char> bin;
  std::string json = serialize_gltf_with_external_bin(model, bin_uri, bin);
  StagedFile bin_file(bin_path.string(), bin.data(), bin.size());
  StagedFile json_file(out_path, json.data(), json.size());
  bin_file.commit();
  json_file.commit();
}

}  // namespace aiw
