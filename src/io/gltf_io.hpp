// glTF input and output (tinygltf): read every skinned primitive of a .glb/.gltf, and write the same
// file back with new JOINTS_n/WEIGHTS_n and everything else kept.
//
// Bind space (glTF 2.0 spec, "Skins"): a skinned mesh's own node transform is ignored; POSITION is
// in the space that the inverse bind matrices map into each joint's frame. So vertex positions are
// used as stored, and joint j's bind position is inverse(inverse_bind[j]) * (0,0,0,1).
#pragma once
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "core/shared_constants.h"

namespace aiw {

// kMaxInfluences (8: JOINTS_0 + JOINTS_1): core/shared_constants.h.

// The most joints one skin may have. Real rigs have tens to a few hundred (the dev set: at most 51); each
// weighted joint costs the bind one distance field and the bind-pose check compares every pair of
// joints, so a skin with tens of thousands (cheap to write in a small upload) would stall a server.
constexpr size_t kMaxSkinJoints = 1024;
// The most vertices (and 3x that many indices) all skinned primitives of a file may have together, counted
// per primitive. Primitives may share one accessor, so without a bound a small upload listing one accessor
// in thousands of primitives would be decoded thousands of times (gigabytes). Real characters have up to a
// few million vertices.
constexpr size_t kMaxSkinnedVertices = size_t(1) << 23;

// A child node of a joint that is not a joint of the skin and draws nothing (no mesh): the exporter's bone
// tail (`*_end`) or a helper. It says where the joint's bone ends (docs/method.md, "Rigs of real game characters").
struct TipNode {
  int node = -1;
  std::string name;
  glm::dmat4 local{1.0};  // the node's matrix relative to its joint (the chain of local matrices below it)
};

struct SkinJoint {
  int node = -1;                 // glTF node index
  std::string name;              // node name, or "node<N>" when the node has none
  int parent = -1;               // index into Skin::joints of the nearest ancestor joint of this skin, -1 if none
  glm::dmat4 inverse_bind{1.0};  // skin.inverseBindMatrices[j] (identity when the skin has none)
  glm::dmat4 rest_world{1.0};    // the node's world matrix in the file's rest pose (node TRS/matrix chain)
  std::vector<TipNode> tips;     // its child nodes that are not joints of this skin and have no mesh
};

struct Skin {
  int index = -1;  // index into model.skins
  std::string name;
  int skeleton = -1;              // skin.skeleton as stored (-1 when absent)
  std::vector<SkinJoint> joints;  // in the order of skin.joints: JOINTS_n values index this list
};

struct SkinnedPrimitive {
  int mesh = -1, primitive = -1;      // model.meshes[mesh].primitives[primitive]
  int node = -1;                      // the (first) node that instantiates this mesh with a skin
  int skin = -1;                      // index into GltfDocument::skins (== model skin index)
  std::vector<glm::vec3> positions;   // POSITION, as stored (bind space)
  std::vector<glm::uvec3> triangles;  // from indices (or none) and mode TRIANGLES/STRIP/FAN; other modes: empty
  // The file's own influences (JOINTS_0/WEIGHTS_0 and _1), decoded from any component type, each row
  // normalised to sum 1. original_influences is 0 when the file has none. A row that cannot be used (a NaN,
  // infinite or negative weight, a weighted joint outside the skin, or all weights zero) is stored as all
  // zero and marked 0 in original_valid; bind replaces such rows, compare skips them in a reference.
  int original_influences = 0;
  std::vector<std::array<uint16_t, kMaxInfluences>> original_joints;
  std::vector<std::array<float, kMaxInfluences>> original_weights;
  std::vector<uint8_t> original_valid;  // per vertex (when original_influences > 0): 1 = usable row
  size_t invalid_original_rows() const;
};

struct GltfDocument {
  std::string path;
  tinygltf::Model model;    // the whole file, kept so that save_gltf writes everything else back unchanged
  std::vector<Skin> skins;  // one per model.skins entry, same order
  std::vector<SkinnedPrimitive> primitives;  // every (mesh, primitive) instantiated by a node with a skin
  std::vector<int> node_parent;              // parent node of each node, -1 for roots
  std::vector<std::string> warnings;         // things the loader repaired or ignored
};

// Loads a .glb or .gltf (external or data-URI buffers). Throws aiw::Error(Input) naming the file and
// the object (mesh, primitive, accessor, skin) for anything malformed: unreadable or truncated file,
// no skin, an accessor out of its buffer, NaN positions, a mesh skinned by two different skins, ...
GltfDocument load_gltf(const std::string& path);
// The same from bytes in memory (a service's upload, a fuzzer's input); `label` names them in messages
// and becomes GltfDocument::path. No file is ever opened: a buffer with an external URI is an error,
// an image with one is skipped with a warning. Empty bytes are an error too.
GltfDocument load_gltf_bytes(const std::string& bytes, const std::string& label);

// New influences for one SkinnedPrimitive (same order as GltfDocument::primitives).
struct PrimitiveInfluences {
  int k = 4;                                                 // 4 writes JOINTS_0/WEIGHTS_0, 8 also JOINTS_1/WEIGHTS_1
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;  // per vertex; unused slots 0
  std::vector<std::array<float, kMaxInfluences>> weights;    // per vertex; unused slots 0, sum 1
};

// Writes `doc` to out_path (.glb or .gltf by extension) with each primitive's JOINTS_n/WEIGHTS_n
// replaced by `influences` and nothing else changed. Atomic: writes a temporary file in the target
// folder and renames it over out_path, so a failure leaves no partial file and never clobbers an
// existing one. Throws aiw::Error(Output) on failure.
void save_gltf(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences,
               const std::string& out_path);
// The .glb that save_gltf writes for a .glb out_path, as bytes (the same bytes, by construction).
std::string encode_glb(const GltfDocument& doc, const std::vector<PrimitiveInfluences>& influences);

// Every element of accessor `index` decoded to doubles (normalized integers scaled to [0,1]/[-1,1], sparse
// values applied), `components` per element. Bounds-checked; throws aiw::Error(Input) naming `label`.
std::vector<double> read_accessor_values(const tinygltf::Model& model, int index, const std::string& label,
                                         int& components);

// The local matrix of a node (matrix, or T*R*S), and every node's world matrix given local ones.
glm::dmat4 node_local_matrix(const tinygltf::Node& node);
std::vector<glm::dmat4> node_world_matrices(const GltfDocument& doc, const std::vector<glm::dmat4>& local);

}  // namespace aiw
