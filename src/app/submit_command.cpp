// `aiw submit IN -o OUT --server URL [bind options]`: uploads a character to `aiw serve`, shows the
// job's progress, downloads the result (and report, preview) and exits with `aiw bind`'s exit codes.
#include <httplib.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "service/auth.hpp"

namespace aiw {

void add_submit_command(CLI::App& app, SubmitCommand& cmd) {
  CLI::App* c = app.add_subcommand("submit", "bind a character on an aiw service (aiw serve) and download the result");
  c->add_option("input", cmd.input, "the rigged character (.glb, or a self-contained .gltf)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", cmd.output, "where to write the bound character (.glb)")->required();
  c->add_option("--server", cmd.server, "the service, e.g. http://127.0.0.1:8080")->required();
  c->add_option("--anatomy", cmd.anatomy,
                "anatomy manifest (JSON; it and the OBJ meshes it names are uploaded), or 'auto': the server fits the "
                "full-body template first (docs/anatomy-fit.md)")
      ->check(CLI::ExistingFile | CLI::IsMember({"auto"}));
  c->add_option("--rig", cmd.rig,
                "with --anatomy auto: joint names, auto|hierarchy|mixamo|unreal|unity|vrm|rigify|...");
  c->add_option("--map", cmd.map_file, "with --anatomy auto: JSON joint map (sent with the job)")
      ->check(CLI::ExistingFile);
  c->add_option("--report", cmd.report, "also download the job's JSON report to this file");
  c->add_option("--preview", cmd.preview, "also download the preview sheet (PNG; needs a worker with a Vulkan device)");
  c->add_option("--token-file", cmd.token_file, "a file whose first token is sent as the bearer token");
  c->add_option("--idempotency-key", cmd.idempotency_key, "retrying with the same key resumes the same job");
  c->add_option("--timeout", cmd.timeout, "seconds to wait for the job (0: no limit)")->default_val(0);
  c->add_option("--resolution", cmd.resolution, "voxels along the longest axis of the skin (server default 256)")
      ->check(CLI::Range(8, 2048));
  c->add_option("--alpha", cmd.alpha, "bind smoothness alpha of Eq. 2, in [0, 1]")->check(CLI::Range(0.0, 1.0));
  c->add_option("--max-influences", cmd.max_influences, "most joints per vertex (1-8)")->check(CLI::Range(1, 8));
  c->add_option("--prune", cmd.prune, "drop weights below this share")->check(CLI::Range(0.0, 0.99));
  c->add_option("--neighbors", cmd.neighbors, "voxel neighbourhood of the distance: 26 or 6")
      ->check(CLI::IsMember({"6", "26"}));
  c->add_option("--include-joints", cmd.include_joints, "joints to weight even if the rules would not (globs)")
      ->delimiter(',');
  c->add_option("--exclude-joints", cmd.exclude_joints, "joints never to weight (globs)")->delimiter(',');
  c->add_flag("--verify", cmd.verify, "the worker also runs the CPU reference and fails on any difference");
  c->add_flag("-q,--quiet", cmd.quiet, "print nothing but errors");
}

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Input, "cannot open " + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The OBJ paths a manifest names (bones[].meshes and muscles[].meshes), as written.
std::set<std::string> manifest_meshes(const std::string& path, const std::string& text) {
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(text, nullptr, true, true);
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path + ": not valid JSON: " + e.what());
  }
  std::set<std::string> out;
  for (const char* list : {"bones", "muscles"})
    if (m.is_object() && m.contains(list) && m[list].is_array())
      for (const auto& e : m[list])
        if (e.is_object() && e.contains("meshes") && e["meshes"].is_array())
          for (const auto& p : e["meshes"])
            if (p.is_string()) out.insert(p.get<std::string>());
  return out;
}

std::string query_of(const SubmitCommand& cmd) {
  httplib::Params p;
  auto add = [&](const char* key, const std::string& v) {
    if (!v.empty()) p.emplace(key, v);
  };
  add("resolution", cmd.resolution);
  add("alpha", cmd.alpha);
  add("max-influences", cmd.max_influences);
  add("prune", cmd.prune);
  add("neighbors", cmd.neighbors);
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  add("include-joints", join(cmd.include_joints));
  add("exclude-joints", join(cmd.exclude_joints));
  if (cmd.verify) p.emplace("verify", "true");
  if (cmd.anatomy == "auto") p.emplace("anatomy", "auto");
  add("rig", cmd.rig);
  if (!cmd.map_file.empty()) p.emplace("map", read_all(cmd.map_file));
  p.emplace("name", std::filesystem::path(cmd.input).filename().string());
  return httplib::detail::params_to_query_str(p);
}

// The "error" of an answer, as "code: message" (or the raw body).
std::string error_text(const httplib::Result& r) {
  try {
    const nlohmann::json j = nlohmann::json::parse(r->body);
    return j.at("error").at("message").get<std::string>();
  } catch (const std::exception&) {
    return "HTTP " + std::to_string(r->status) + " " + r->body.substr(0, 200);
  }
}

// What `aiw bind` would exit with for an HTTP refusal.
ErrorKind kind_of_status(int status, const std::string& body = "") {
  if (status == 400 || status == 401 || status == 403) return ErrorKind::Usage;
  if (status == 422 && body.find("\"cannot_bind\"") != std::string::npos) return ErrorKind::Bind;
  if (status == 413 || status == 415 || status == 422) return ErrorKind::Input;
  if (status == 507) return ErrorKind::Device;
  return ErrorKind::Internal;
}

class Client {
 public:
  Client(const SubmitCommand& cmd) : cmd_(cmd), http_(cmd.server) {
    if (!http_.is_valid()) fail(ErrorKind::Usage, "--server " + cmd.server + ": write http://HOST:PORT");
    http_.set_connection_timeout(10, 0);
    http_.set_read_timeout(600, 0);
    http_.set_write_timeout(600, 0);
    if (!cmd.token_file.empty()) http_.set_bearer_token_auth(load_tokens(cmd.token_file).front());
  }

  httplib::Result check(httplib::Result r, const std::string& what) {
    if (!r)
      fail(ErrorKind::Device,
           "cannot reach the service at " + cmd_.server + " (" + what + "): " + httplib::to_string(r.error()));
    return r;
  }

  std::string upload() {
    const std::string path = "/v1/binds?" + query_of(cmd_);
    httplib::Headers headers;
    if (!cmd_.idempotency_key.empty()) headers.emplace("Idempotency-Key", cmd_.idempotency_key);
    for (int attempt = 0;; ++attempt) {
      httplib::Result r = check(cmd_.anatomy.empty() || cmd_.anatomy == "auto"
                                    ? http_.Post(path, headers, read_all(cmd_.input), "model/gltf-binary")
                                    : http_.Post(path, headers, multipart()),
                                "upload");
      if (r->status == 429 && attempt < 20) {  // queue full: wait as told
        const int wait = std::max(1, std::atoi(r->get_header_value("Retry-After").c_str()));
        note("the queue is full; retrying in " + std::to_string(wait) + " s");
        std::this_thread::sleep_for(std::chrono::seconds(wait));
        continue;
      }
      if (r->status != 202) fail(kind_of_status(r->status, r->body), error_text(r));
      return nlohmann::json::parse(r->body).at("id").get<std::string>();
    }
  }

  httplib::MultipartFormDataItems multipart() {
    httplib::MultipartFormDataItems items;
    items.push_back(
        {"model", read_all(cmd_.input), std::filesystem::path(cmd_.input).filename().string(), "model/gltf-binary"});
    const std::string manifest = read_all(cmd_.anatomy);
    items.push_back({"anatomy", manifest, "anatomy.json", "application/json"});
    const std::filesystem::path dir = std::filesystem::path(cmd_.anatomy).parent_path();
    for (const std::string& mesh : manifest_meshes(cmd_.anatomy, manifest)) {
      if (std::filesystem::path(mesh).is_absolute())
        fail(ErrorKind::Input, cmd_.anatomy + ": mesh " + mesh + " is an absolute path; the service takes paths " +
                                   "relative to the manifest");
      items.push_back({"mesh", read_all((dir / mesh).string()), mesh, "text/plain"});
    }
    return items;
  }

  // Polls the job until it is final, printing its stage when it changes; returns the final status.
  nlohmann::json wait(const std::string& id) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string last;
    for (;;) {
      httplib::Result r = check(http_.Get(("/v1/binds/" + id).c_str()), "status");
      if (r->status != 200) fail(kind_of_status(r->status), error_text(r));
      const nlohmann::json j = nlohmann::json::parse(r->body);
      const std::string status = j.at("status");
      std::string line = status;
      if (status == "queued" && j["position"].is_number())
        line += " (position " + std::to_string(j["position"].get<int>()) + ")";
      if (status == "running")
        line = j.value("stage", "") + " " + std::to_string(int(100 * j.value("fraction", 0.0))) + "%";
      if (line != last) note(line), last = line;
      if (status == "done" || status == "failed" || status == "cancelled") return j;
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (cmd_.timeout > 0 && waited > cmd_.timeout) {
        http_.Delete(("/v1/binds/" + id).c_str());
        fail(ErrorKind::Cancelled, "job " + id + " did not finish within --timeout " +
                                       std::to_string(int(cmd_.timeout)) + " s; cancelled it");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }

  std::string download(const std::string& id, const std::string& what) {
    httplib::Result r = check(http_.Get(("/v1/binds/" + id + "/" + what).c_str()), "download");
    if (r->status != 200) fail(kind_of_status(r->status), "job " + id + ": " + what + ": " + error_text(r));
    return r->body;
  }

  void note(const std::string& line) const {
    if (!cmd_.quiet) std::fprintf(stderr, "aiw: %s\n", line.c_str());
  }

 private:
  const SubmitCommand& cmd_;
  httplib::Client http_;
};

}  // namespace

int run_submit(const SubmitCommand& cmd) {
  ::signal(SIGPIPE, SIG_IGN);  // a server refusing an upload (413) closes the socket while we write
  const auto t0 = std::chrono::steady_clock::now();
  if (std::filesystem::path(cmd.output).extension() != ".glb")
    fail(ErrorKind::Usage, "output " + cmd.output + " must end in .glb");
  for (const auto& [path, ext] : {std::pair{cmd.output, ".glb"}, {cmd.report, ".json"}, {cmd.preview, ".png"}}) {
    if (path.empty()) continue;
    const auto folder = std::filesystem::path(path).has_parent_path() ? std::filesystem::path(path).parent_path()
                                                                      : std::filesystem::path(".");
    if (!std::filesystem::is_directory(folder))
      fail(ErrorKind::Output, "cannot write " + path + ": folder " + folder.string() + " does not exist");
    if (std::filesystem::path(path).extension() != ext)
      fail(ErrorKind::Usage, "output " + path + " must end in " + ext);
  }
  Client client(cmd);
  const std::string id = client.upload();
  client.note("job " + id + " on " + cmd.server);
  const nlohmann::json status = client.wait(id);
  for (const auto& w : status.value("warnings", nlohmann::json::array()))
    client.note("warning: " + w.get<std::string>());
  if (status["status"] == "cancelled") fail(ErrorKind::Cancelled, "job " + id + " was cancelled");
  if (status["status"] == "failed") {
    const nlohmann::json& e = status["error"];
    std::fprintf(stderr, "aiw: error: %s\n", e.value("message", "the job failed").c_str());
    return e.value("exit_code", int(ErrorKind::Internal));
  }
  const std::string glb = client.download(id, "result");
  const std::string report = cmd.report.empty() ? "" : client.download(id, "report");
  const std::string preview = cmd.preview.empty() ? "" : client.download(id, "preview.png");
  write_file_atomically(cmd.output, glb);
  if (!cmd.report.empty()) write_file_atomically(cmd.report, report);
  if (!cmd.preview.empty()) write_file_atomically(cmd.preview, preview);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  client.note("wrote " + cmd.output + " in " + std::to_string(int(total * 1000 + 0.5)) + " ms (job " + id + ")");
  return 0;
}

}  // namespace aiw
