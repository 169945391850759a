#include "service/static_files.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

namespace aiw {

namespace fs = std::filesystem;

namespace {

bool safe_segment(const std::string& s) {
  if (s.empty() || s[0] == '.' || s.size() > 255) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

std::string content_type_of(const std::string& ext) {
  static const std::map<std::string, std::string> types = {{".html", "text/html; charset=utf-8"},
                                                           {".js", "text/javascript; charset=utf-8"},
                                                           {".mjs", "text/javascript; charset=utf-8"},
                                                           {".css", "text/css; charset=utf-8"},
                                                           {".json", "application/json"},
                                                           {".png", "image/png"},
                                                           {".jpg", "image/jpeg"},
                                                           {".svg", "image/svg+xml"},
                                                           {".ico", "image/x-icon"},
                                                           {".glb", "model/gltf-binary"},
                                                           {".wasm", "application/wasm"},
                                                           {".txt", "text/plain; charset=utf-8"},
                                                           {".map", "application/json"},
                                                           {".woff2", "font/woff2"}};
  const auto it = types.find(ext);
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace

std::optional<StaticFile> find_static_file(const std::string& root, const std::string& request_path,
                                           std::string& redirect) {
  redirect.clear();
  if (root.empty() || request_path.empty() || request_path[0] != '/') return std::nullopt;
  fs::path rel;
  size_t start = 1;
  while (start < request_path.size()) {
    const size_t slash = std::min(request_path.find('/', start), request_path.size());
    const std::string seg = request_path.substr(start, slash - start);
    if (!safe_segment(seg)) return std::nullopt;
    rel /= seg;
    start = slash + 1;
  }
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path full = base / rel;
  if (fs::is_directory(full, ec)) {
    if (request_path.back() != '/') {
      redirect = request_path + "/";
      return std::nullopt;
    }
    full /= "index.html";
  }
  const fs::path real = fs::canonical(full, ec);
  if (ec || !fs::is_regular_file(real, ec)) return std::nullopt;
  const std::string b = base.string() + "/", r = real.string();
  if (r.compare(0, b.size(), b) != 0) return std::nullopt;  // a link leading out of the root
  std::ifstream in(real, std::ios::binary);
  if (!in) return std::nullopt;
  StaticFile f;
  f.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  f.content_type = content_type_of(real.extension().string());
  return f;
}

std::string default_web_root(const std::string& option) {
  if (!option.empty()) return option;
  std::error_code ec;
#ifdef AIW_SOURCE_DIR
  if (fs::is_directory(fs::path(AIW_SOURCE_DIR) / "web", ec)) return (fs::path(AIW_SOURCE_DIR) / "web").string();
#endif
#ifdef AIW_WEB_INSTALL_DIR
  if (fs::is_directory(AIW_WEB_INSTALL_DIR, ec)) return AIW_WEB_INSTALL_DIR;
#endif
  return "";
}

}  // namespace aiw
