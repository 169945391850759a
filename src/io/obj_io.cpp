// Wavefront OBJ reader and writer (see obj_io.hpp). The whole file is read into memory and scanned line by
// line with std::from_chars, so a 50k-face BodyParts3D file loads in milliseconds.
#include "io/obj_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace aiw {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits one line (comment already removed) into whitespace-separated tokens.
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
}

std::string quoted(std::string_view token) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  out.append(token.substr(0, kMax));
  out.append(token.size() > kMax ? "...'" : "'");
  return out;
}

class ObjParser {
 public:
  explicit ObjParser(const std::string& path) : path_(path) {}

  TriMesh parse(std::string_view text) {
    std::vector<std::string_view> tokens;
    std::vector<uint32_t> polygon;
    size_t start = 0;
    while (start < text.size()) {
      ++line_;
      size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(start, end - start);
      start = end + 1;
      if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      split_tokens(line, tokens);
      if (tokens.empty()) continue;
      if (tokens[0] == "v") {
        read_vertex(tokens);
      } else if (tokens[0] == "f") {
        read_face(tokens, polygon);
      }
      // Every other statement (vt, vn, o, g, s, usemtl, mtllib, l, p, ...) carries nothing we use.
    }
    if (mesh_.triangles.empty())
      error_file("has no faces ('f' lines); export the mesh as polygons, not as points or lines");
    if (max_index_ > mesh_.positions.size())
      error_line(max_index_line_, "face index " + std::to_string(max_index_) + " is past the " +
                                      std::to_string(mesh_.positions.size()) +
                                      " vertices of the file; the file is truncated or corrupt");
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void error_file(const std::string& what) const { fail(ErrorKind::Input, path_ + ": " + what); }
  [[noreturn]] void error_line(size_t line, const std::string& what) const {
    fail(ErrorKind::Input, path_ + ":" + std::to_string(line) + ": " + what);
  }

  double number(std::string_view token) const {
    std::string_view s = token;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);  // from_chars does not take a leading '+'
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || ptr != s.data() + s.size())
      error_line(line_, quoted(token) + " is not a number; fix the vertex line");
    if (!std::isfinite(value)) error_line(line_, quoted(token) + " is not a finite number; fix the vertex line");
    return value;
  }

  void read_vertex(const std::vector<std::string_view>& tokens) {
    if (tokens.size() < 4)
      error_line(line_, "a vertex needs 3 coordinates ('v x y z'), this one has " + std::to_string(tokens.size() - 1));
    const double x = number(tokens[1]), y = number(tokens[2]), z = number(tokens[3]);
    for (size_t i = 4; i < tokens.size(); ++i) number(tokens[i]);  // w or colours: checked, not kept
    mesh_.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }

  // One `i`, `i/t`, `i//n` or `i/t/n` token -> 0-based vertex index.
  uint32_t vertex_index(std::string_view token) {
    const char* begin = token.data();
    const char* end = token.data() + token.size();
    long long index = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, index);
    bool ok = ec == std::errc() && (ptr == end || *ptr == '/');
    for (const char* c = ptr; ok && c != end; ++c) ok = (*c == '/' || *c == '-' || (*c >= '0' && *c <= '9'));
    if (!ok) error_line(line_, quoted(token) + " is not a face vertex (forms: i, i/t, i//n, i/t/n)");
    const long long defined = static_cast<long long>(mesh_.positions.size());
    if (index == 0) error_line(line_, "face index 0 is invalid (OBJ indices start at 1)");
    if (index < 0) {
      // Relative index: -1 is the last vertex defined before this line.
      if (-index > defined)
        error_line(line_, "relative face index " + std::to_string(index) + " reaches before the first vertex (only " +
                              std::to_string(defined) + " defined so far)");
      return static_cast<uint32_t>(defined + index);
    }
    if (index > static_cast<long long>(UINT32_MAX))
      error_line(line_, "face index " + std::to_string(index) + " is out of range");
    // Positive indices are checked against the final vertex count once the file is read.
    if (static_cast<uint64_t>(index) > max_index_) {
      max_index_ = static_cast<uint64_t>(index);
      max_index_line_ = line_;
    }
    return static_cast<uint32_t>(index - 1);
  }

  void read_face(const std::vector<std::string_view>& tokens, std::vector<uint32_t>& polygon) {
    if (tokens.size() < 4)
      error_line(line_, "a face needs at least 3 vertices, this one has " + std::to_string(tokens.size() - 1));
    polygon.clear();
    for (size_t i = 1; i < tokens.size(); ++i) polygon.push_back(vertex_index(tokens[i]));
    for (size_t i = 2; i < polygon.size(); ++i) mesh_.triangles.emplace_back(polygon[0], polygon[i - 1], polygon[i]);
  }

  std::string path_;
  TriMesh mesh_;
  size_t line_ = 0;
  uint64_t max_index_ = 0;  // largest positive (1-based) index seen, and its line
  size_t max_index_line_ = 0;
};

}  // namespace

TriMesh load_obj(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(ErrorKind::Input, path + ": is a folder, not an OBJ file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, path + ": cannot open the OBJ file; check the path");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail(ErrorKind::Input, path + ": cannot read the OBJ file");
  const std::string text = std::move(buffer).str();
  return ObjParser(path).parse(text);
}

TriMesh load_obj_text(const std::string& text, const std::string& label) { return ObjParser(label).parse(text); }

void save_obj(const TriMesh& mesh, const std::string& path, const std::string& header, int decimals) {
  std::string out;
  out.reserve(mesh.positions.size() * 32 + mesh.triangles.size() * 24 + header.size() + 64);
  size_t start = 0;
  while (start < header.size()) {
    size_t end = header.find('\n', start);
    if (end == std::string::npos) end = header.size();
    out += "# " + header.substr(start, end - start) + "\n";
    start = end + 1;
  }
  char line[160];
  for (const auto& p : mesh.positions) {
    std::snprintf(line, sizeof line, "v %.*f %.*f %.*f\n", decimals, double(p.x), decimals, double(p.y), decimals,
                  double(p.z));
    out += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);
    out += line;
  }
  write_file_atomically(path, out);
}

}  // namespace aiw
