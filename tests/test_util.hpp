// Small helpers shared by the tests: paths into the bundled data, a self-deleting temporary folder,
// whole-file read/write, and running a shell command to capture its output and exit status.
#pragma once
#include <sys/wait.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace aiw::test {

namespace fs = std::filesystem;

// The bundled rigged models, relative to data/rigged/.
inline const std::vector<std::string> kRiggedModels = {
    "khronos-RiggedSimple/RiggedSimple.glb", "khronos-SimpleSkin/SimpleSkin.gltf",
    "khronos-CesiumMan/CesiumMan.glb",       "khronos-Fox/Fox.glb",
    "khronos-RiggedFigure/RiggedFigure.glb", "threejs-RobotExpressive/RobotExpressive.glb"};

// A path under the bundled data folder (AIW_DATA_DIR), e.g. data_path("rigged/khronos-Fox/Fox.glb").
inline fs::path data_path(const std::string& relative) {
#ifdef AIW_DATA_DIR
  return fs::path(AIW_DATA_DIR) / relative;
#else
  return fs::path("data") / relative;
#endif
}

// Every bundled rigged model file (.glb/.gltf in the folders of data/rigged/, which also holds peers.json), sorted.
inline std::vector<fs::path> rigged_model_files() {
  std::vector<fs::path> files;
  for (const auto& dir : fs::directory_iterator(data_path("rigged")))
    if (dir.is_directory())
      for (const auto& f : fs::directory_iterator(dir.path()))
        if (f.path().extension() == ".glb" || f.path().extension() == ".gltf") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A fresh empty folder under the system temp folder, removed with everything in it on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "aiw-test") {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() / (tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  // The names of the entries directly inside the folder.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename().string());
    return names;
  }

 private:
  fs::path path_;
};

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("test: cannot open " + path.string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("test: cannot write " + path.string());
}

struct CommandResult {
  int exit_code = -1;  // the command's exit status; -1 when it could not be run or was killed
  std::string output;  // stdout and stderr together
};

// Runs `command` with /bin/sh, stderr merged into stdout.
inline CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  int status = ::pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

#ifdef AIW_EXE
// Runs the aiw executable under test with `args` (a shell-quoted argument string).
inline CommandResult run_aiw(const std::string& args) { return run_command(std::string(AIW_EXE) + " " + args); }
#endif

// Whether a program is on PATH.
inline bool have_program(const std::string& name) {
  return run_command("command -v '" + name + "' >/dev/null").exit_code == 0;
}

// Quotes a path for a shell command line.
inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace aiw::test
