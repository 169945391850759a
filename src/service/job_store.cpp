#include "service/job_store.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "service/job_id.hpp"

namespace aiw {

namespace fs = std::filesystem;

namespace {

std::optional<std::string> read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return bytes;
}

}  // namespace

const char* artifact_file(Artifact a) {
  switch (a) {
    case Artifact::Input: return "input";
    case Artifact::Result: return "result.glb";
    case Artifact::Report: return "report.json";
    case Artifact::Preview: return "preview.png";
  }
  return "input";
}

JobStore::JobStore(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "jobs", ec);
  if (ec || !fs::is_directory(fs::path(dir) / "jobs", ec))
    fail(ErrorKind::Output,
         "cannot create the job store " + dir + "/jobs: " + ec.message() + "; choose another --store");
}

std::string JobStore::job_dir(const std::string& id) const {
  if (!is_job_id(id)) fail(ErrorKind::Internal, "job store: not a job id");
  return (fs::path(dir_) / "jobs" / id).string();
}

void JobStore::create(const JobRecord& record, const std::string& input, const AnatomyFiles* anatomy) {
  const std::string d = job_dir(record.id);
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) fail(ErrorKind::Output, "cannot create " + d + ": " + ec.message());
  write_file_atomically(d + "/input", input);
  if (anatomy) {  // raw files (an OBJ need not be UTF-8) and an index of their names (checked ASCII paths)
    nlohmann::json names = nlohmann::json::array();
    for (const auto& [name, text] : anatomy->meshes) {
      write_file_atomically(d + "/mesh-" + std::to_string(names.size()), text);
      names.push_back(name);
    }
    write_file_atomically(d + "/manifest", anatomy->manifest);
    write_file_atomically(d + "/anatomy.json", nlohmann::json{{"meshes", names}}.dump());
  }
  save(record);
}

void JobStore::save(const JobRecord& record) {
  write_file_atomically(job_dir(record.id) + "/status.json", record.to_json().dump(1) + "\n");
}

void JobStore::save_outputs(const std::string& id, const std::string& glb, const std::string& report,
                            const std::string& png) {
  const std::string d = job_dir(id);
  write_file_atomically(d + "/result.glb", glb);
  write_file_atomically(d + "/report.json", report);
  if (!png.empty()) write_file_atomically(d + "/preview.png", png);
}

std::vector<JobRecord> JobStore::load_all(std::vector<std::string>& problems) const {
  std::vector<JobRecord> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir_) / "jobs", ec)) {
    const std::string name = e.path().filename().string();
    if (!is_job_id(name) || !e.is_directory()) {
      problems.push_back(e.path().string() + ": not a job folder; ignored");
      continue;
    }
    const auto text = read_whole(e.path() / "status.json");
    if (!text) {
      problems.push_back(e.path().string() + ": no status.json (accepted while the server stopped?); ignored");
      continue;
    }
    try {
      JobRecord r = JobRecord::from_json(nlohmann::json::parse(*text));
      if (r.id != name) throw std::runtime_error("its id is " + r.id);
      out.push_back(std::move(r));
    } catch (const std::exception& ex) {
      problems.push_back(e.path().string() + "/status.json: unreadable (" + ex.what() + "); ignored");
    }
  }
  return out;
}

std::optional<std::string> JobStore::read(const std::string& id, Artifact what) const {
  return read_whole(fs::path(job_dir(id)) / artifact_file(what));
}

std::optional<AnatomyFiles> JobStore::read_anatomy(const std::string& id) const {
  const fs::path d = job_dir(id);
  const auto index = read_whole(d / "anatomy.json");
  const auto manifest = read_whole(d / "manifest");
  if (!index || !manifest) return std::nullopt;
  AnatomyFiles f;
  f.manifest = *manifest;
  const auto names = nlohmann::json::parse(*index).at("meshes").get<std::vector<std::string>>();
  for (size_t i = 0; i < names.size(); ++i) {
    const auto text = read_whole(d / ("mesh-" + std::to_string(i)));
    if (!text) return std::nullopt;
    f.meshes[names[i]] = *text;
  }
  return f;
}

void JobStore::remove(const std::string& id) {
  std::error_code ec;
  fs::remove_all(job_dir(id), ec);
}

}  // namespace aiw
