#include "anatomy/manifest_meshes.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace aiw {
namespace {

using json = nlohmann::json;

double metres_per(const json& v) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    return s == "m" ? 1.0 : s == "cm" ? 0.01 : s == "mm" ? 0.001 : 1.0;
  }
  return v.is_number() ? v.get<double>() : 1.0;
}

// The manifest's "transform" (already validated by load_anatomy): a column-major matrix, or T * R * S.
glm::dmat4 transform_of(const json& v) {
  glm::dmat4 m(1.0);
  if (!v.is_object()) return m;
  if (v.contains("matrix")) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = v["matrix"][size_t(c * 4 + r)].get<double>();
    return m;
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (v.contains("translation"))
    for (int i = 0; i < 3; ++i) t[3][i] = v["translation"][size_t(i)].get<double>();
  if (v.contains("rotation")) {
    double q[4];
    for (int i = 0; i < 4; ++i) q[i] = v["rotation"][size_t(i)].get<double>();
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double x = q[0] / len, y = q[1] / len, z = q[2] / len, w = q[3] / len;
    r[0][0] = 1 - 2 * (y * y + z * z), r[0][1] = 2 * (x * y + z * w), r[0][2] = 2 * (x * z - y * w);
    r[1][0] = 2 * (x * y - z * w), r[1][1] = 1 - 2 * (x * x + z * z), r[1][2] = 2 * (y * z + x * w);
    r[2][0] = 2 * (x * z + y * w), r[2][1] = 2 * (y * z - x * w), r[2][2] = 1 - 2 * (x * x + y * y);
  }
  if (v.contains("scale"))
    for (int i = 0; i < 3; ++i) s[i][i] = v["scale"][size_t(i)].get<double>();
  return t * r * s;
}

}  // namespace

ManifestMeshes load_manifest_meshes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot open the anatomy manifest; check the path");
  std::stringstream text;
  text << in.rdbuf();
  json root;
  try {
    root = json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const std::exception&) {
    root = json();  // load_anatomy reports the syntax error with its position
  }
  // A stand-in document: one skin with every joint the bones name.
  GltfDocument doc;
  doc.path = "(no glTF)";
  Skin skin;
  skin.index = 0;
  std::set<std::string> seen;
  if (root.is_object() && root.contains("bones") && root["bones"].is_array())
    for (size_t i = 0; i < root["bones"].size(); ++i) {
      const json& b = root["bones"][i];
      if (!b.is_object()) continue;
      if (b.contains("gltf_nodes"))
        fail(ErrorKind::Input, path + ": bones[" + std::to_string(i) +
                                   "]: uses \"gltf_nodes\", which need the manifest's glTF; this tool reads OBJ "
                                   "\"meshes\" only (export the nodes as OBJ files)");
      if (b.contains("joint") && b["joint"].is_string() && seen.insert(b["joint"].get<std::string>()).second) {
        SkinJoint j;
        j.node = int(skin.joints.size());
        j.name = b["joint"].get<std::string>();
        skin.joints.push_back(j);
      }
    }
  if (root.is_object() && root.contains("muscles") && root["muscles"].is_array())
    for (size_t i = 0; i < root["muscles"].size(); ++i)
      if (root["muscles"][i].is_object() && root["muscles"][i].contains("gltf_nodes"))
        fail(ErrorKind::Input, path + ": muscles[" + std::to_string(i) +
                                   "]: uses \"gltf_nodes\", which need the manifest's glTF; this tool reads OBJ "
                                   "\"meshes\" only (export the nodes as OBJ files)");
  doc.skins.push_back(skin);
  ManifestMeshes out;
  out.anatomy = load_anatomy(path, doc);
  double units = 1.0, skin_units = 1.0;
  if (root.contains("units")) units = metres_per(root["units"]);
  if (root.contains("skin_units")) skin_units = metres_per(root["skin_units"]);
  glm::dmat4 scale(1.0);
  scale[0][0] = scale[1][1] = scale[2][2] = units / skin_units;
  out.obj_to_skin = (root.contains("transform") ? transform_of(root["transform"]) : glm::dmat4(1.0)) * scale;
  out.skin_metres_per_unit = skin_units;
  return out;
}

}  // namespace aiw
