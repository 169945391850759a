#include "service/http_api.hpp"

#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "service/auth.hpp"
#include "service/job_id.hpp"
#include "service/job_runner.hpp"
#include "service/page_routes.hpp"
#include "service/static_files.hpp"

namespace aiw {
namespace {

using httplib::Request;
using httplib::Response;

void reply_json(Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(2) + "\n", "application/json");
}

void reply_error(Response& res, int status, const std::string& code, const std::string& message) {
  reply_json(res, status, {{"error", {{"code", code}, {"message", message}}}});
}

// An error answered before the body was read: the connection cannot be reused.
void reply_early(Response& res, int status, const std::string& code, const std::string& message) {
  reply_error(res, status, code, message);
  res.set_header("Connection", "close");
}

// Printable, short: for echoing what a client sent in a message.
std::string shown(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 48)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out + (s.size() > 48 ? "..." : "");
}

std::string media_type(const Request& req) {
  std::string t = req.get_header_value("Content-Type");
  t = t.substr(0, t.find(';'));
  while (!t.empty() && t.back() == ' ') t.pop_back();
  for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
  return t;
}

// An uploaded part of a multipart body.
struct Part {
  std::string name, filename, data;
};

// A mesh part's file name: the path the manifest gives it, relative and plain ("bones/a.obj").
std::string mesh_key(const std::string& filename) {
  if (filename.empty() || filename.size() > 200 || filename[0] == '/') return "";
  for (char c : filename)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/')) return "";
  const std::string key = std::filesystem::path(filename).lexically_normal().generic_string();
  if (key.empty() || key.rfind("..", 0) == 0 || key.back() == '/') return "";
  return key;
}

class Api {
 public:
  Api(JobBackend& b, Metrics& m, const ApiConfig& c) : backend(b), metrics(m), config(c) {}
  JobBackend& backend;
  Metrics& metrics;
  ApiConfig config;

  std::optional<JobView> job_or_404(const std::string& id, Response& res) {
    if (!is_job_id(id)) {
      reply_error(res, 404, "not_found", "'" + shown(id) + "' is not a job id (ids are 32 lowercase hex digits)");
      return std::nullopt;
    }
    auto v = backend.find(id);
    if (!v) reply_error(res, 404, "not_found", "no job " + id + " (unknown, or its results expired)");
    return v;
  }

  void status(const Request& req, Response& res) {
    if (auto v = job_or_404(req.matches[1], res)) reply_json(res, 200, v->record.api_json(v->position, unix_now()));
  }

  void artifact(const Request& req, Response& res) {
    const std::string what = req.matches[2];
    auto v = job_or_404(req.matches[1], res);
    if (!v) return;
    const JobRecord& r = v->record;
    if (r.state == JobState::Failed) {
      reply_error(res, http_status_of(r.failure->code), r.failure->code, r.failure->message);
      return;
    }
    if (r.state == JobState::Cancelled) {
      reply_error(res, 409, "cancelled", "the job was cancelled; it has no " + what);
      return;
    }
    if (r.state != JobState::Done) {
      std::string where = r.state == JobState::Queued ? "queued (position " + std::to_string(v->position) + ")"
                                                      : "running (" + r.stage + ")";
      reply_error(res, 409, "not_done", "the job is " + where + "; poll GET /v1/binds/" + r.id + " until done");
      return;
    }
    const Artifact a = what == "result"   ? Artifact::Result
                       : what == "report" ? Artifact::Report
                       : what == "input"  ? Artifact::Input
                                          : Artifact::Preview;
    const auto bytes = backend.artifact(r.id, a);
    if (!bytes) {
      if (a == Artifact::Preview)
        reply_error(res, 404, "no_preview", "this job has no preview: its worker had no Vulkan device (preview=auto)");
      else
        reply_error(res, 404, "not_found", "the job's " + what + " is gone (expired)");
      return;
    }
    metrics.bytes_out(bytes->size());
    if (a == Artifact::Result) {
      std::string stem = r.options.value("name", "upload.glb");
      stem = stem.substr(0, stem.rfind('.'));
      res.set_header("Content-Disposition", "attachment; filename=\"" + safe_label(stem, "upload") + "-bound.glb\"");
    }
    res.status = 200;
    res.set_content(*bytes, a == Artifact::Result   ? "model/gltf-binary"
                            : a == Artifact::Report ? "application/json"
                            : a == Artifact::Input  ? "application/octet-stream"
                                                    : "image/png");
  }

  void cancel(const Request& req, Response& res) {
    if (!job_or_404(req.matches[1], res)) return;
    const auto before = backend.find(req.matches[1]);
    if (before && is_final(before->record.state)) {
      reply_error(res, 409, "already_final",
                  std::string("the job is already ") + state_name(before->record.state) + "; nothing to cancel");
      return;
    }
    const auto v = backend.cancel(req.matches[1]);
    if (!v) return reply_error(res, 404, "not_found", "no job " + std::string(req.matches[1]));
    nlohmann::json j = v->record.api_json(v->position, unix_now());
    if (v->record.state == JobState::Running) j["cancel_requested"] = true;
    reply_json(res, 202, j);
  }

  // The body, capped while it arrives (past the cap it is only drained, then refused) and within the
  // upload timeout. false: refused (the answer is in res).
  bool read_body(const httplib::ContentReader& reader, bool multipart, std::string& body, std::vector<Part>& parts,
                 Response& res) {
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t drain = drain_bytes();
    uint64_t total = 0;
    bool too_large = false, too_slow = false, too_many = false;
    bool keep = true;            // store the bytes (false past the cap)
    auto take = [&](size_t n) {  // false: stop reading
      total += n;
      if (total > config.max_upload_bytes) too_large = true, keep = false;
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > config.upload_timeout_s)
        too_slow = true;
      return total <= config.max_upload_bytes + drain && !too_slow;
    };
    bool ok;
    if (multipart) {
      ok = reader(
          [&](const httplib::MultipartFormData& f) {
            if (parts.size() >= 2000) return !(too_many = true);
            parts.push_back({f.name, f.filename, ""});
            return true;
          },
          [&](const char* data, size_t n) {
            if (!take(n)) return false;
            if (keep) parts.back().data.append(data, n);
            return true;
          });
    } else {
      ok = reader([&](const char* data, size_t n) {
        if (!take(n)) return false;
        if (keep) body.append(data, n);
        return true;
      });
    }
    metrics.bytes_in(total);
    if (too_large)
      reply_early(res, 413, "too_large", too_large_message());
    else if (too_slow)
      reply_early(res, 408, "too_slow", "the upload did not arrive within the server's upload timeout");
    else if (too_many)
      reply_early(res, 400, "bad_upload", "more than 2000 parts in the upload");
    else if (!ok)
      reply_early(res, 400, "bad_upload", "the request body could not be read (truncated or malformed)");
    else
      return true;
    return false;
  }

  // An upload refused before its body is used. A body of up to cap + drain_bytes() is read and dropped
  // first, so that a client which sends it all before reading the answer (most do) still reads it; a
  // larger one is answered at once (the client may then see the connection close while it writes).
  void refuse(const Request& req, Response& res, const httplib::ContentReader& reader, int status,
              const std::string& code, const std::string& message) {
    const uint64_t limit = config.max_upload_bytes + drain_bytes();
    const uint64_t declared = req.has_header("Content-Length")
                                  ? std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10)
                                  : 0;
    if (declared <= limit) {
      uint64_t read = 0;
      reader([&](const char*, size_t n) { return (read += n) <= limit; });
      metrics.bytes_in(read);
    }
    reply_early(res, status, code, message);
  }

  // POST /v1/binds: type, size and options are checked before the body is read; the body is read
  // with the size cap and a total timeout; the files are loaded before the job is queued.
  void submit(const Request& req, Response& res, const httplib::ContentReader& reader) {
    const std::string type = media_type(req);
    const bool multipart = type == "multipart/form-data";
    if (!multipart && type != "model/gltf-binary" && type != "model/gltf+json" && type != "application/octet-stream")
      return refuse(req, res, reader, 415, "unsupported_type",
                    "Content-Type '" + shown(type) + "' is not a glTF upload; send model/gltf-binary (a .glb), " +
                        "model/gltf+json (a self-contained .gltf) or multipart/form-data (model, anatomy, mesh parts)");
    if (req.has_header("Content-Length") &&
        std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > config.max_upload_bytes)
      return refuse(req, res, reader, 413, "too_large", too_large_message());
    JobOptions options;
    try {
      options = parse_job_options(req.params, nullptr, config.max_resolution);
    } catch (const Error& e) {
      return refuse(req, res, reader, 400, "bad_options", e.what());
    }
    std::string why;
    if (!backend.ready(why)) {
      res.set_header("Retry-After", "5");
      const bool full = why.rfind("the queue is full", 0) == 0;
      return refuse(req, res, reader, full ? 429 : 503, full ? "queue_full" : "not_ready", why + "; retry later");
    }

    std::string body;
    std::vector<Part> parts;
    if (!read_body(reader, multipart, body, parts, res)) return;

    Submission s;
    s.idempotency_key = req.get_header_value("Idempotency-Key");
    if (s.idempotency_key.size() > 200)
      return reply_error(res, 400, "bad_options", "Idempotency-Key is longer than 200 characters");
    try {
      if (multipart) {
        assemble_parts(parts, req, s);
      } else {
        s.options = options;
        s.input = std::move(body);
      }
      check_submission(s.options, s.input, s.anatomy, backend.local_device());
    } catch (const Error& e) {
      if (e.kind() == ErrorKind::Usage) return reply_error(res, 400, "bad_options", e.what());
      if (e.kind() == ErrorKind::Device) return reply_error(res, 507, "device_too_small", e.what());
      if (e.kind() == ErrorKind::Input || e.kind() == ErrorKind::Bind)
        return reply_error(res, 422, e.kind() == ErrorKind::Input ? "bad_input" : "cannot_bind", e.what());
      throw;
    }
    try {
      auto [view, existing] = backend.submit(std::move(s));
      const JobRecord& r = view.record;
      res.set_header("Location", "/v1/binds/" + r.id);
      if (existing) res.set_header("Idempotent-Replayed", "true");
      reply_json(res, 202,
                 {{"id", r.id},
                  {"status", state_name(r.state)},
                  {"position", view.position >= 0 ? nlohmann::json(view.position) : nlohmann::json()},
                  {"links", {{"self", "/v1/binds/" + r.id}}}});
    } catch (const QueueFull& e) {
      res.set_header("Retry-After", std::to_string(e.retry_after));
      reply_error(res, 429, "queue_full", e.what());
    }
  }

  // How much of an upload past the cap is read and dropped before the 413 (see submit).
  uint64_t drain_bytes() const { return std::min<uint64_t>(config.max_upload_bytes, uint64_t(16) << 20); }

  std::string too_large_message() const {
    return "the upload is larger than this server's limit of " + std::to_string(config.max_upload_bytes >> 20) +
           " MiB (aiw serve --max-upload-mib)";
  }

  // The parts of a multipart upload: "model" (the glTF), optional "anatomy" (the manifest) with one
  // "mesh" part per OBJ it names (the part's file name is the manifest's path for it), optional
  // "options" (JSON, the same keys as the query). Throws Error(Usage) for anything else.
  void assemble_parts(std::vector<Part>& parts, const Request& req, Submission& s) {
    const nlohmann::json* options_json = nullptr;
    nlohmann::json parsed;
    bool have_model = false;
    AnatomyFiles anatomy;
    bool have_anatomy = false;
    for (Part& p : parts) {
      if (p.name == "model" || p.name == "file") {
        if (have_model) fail(ErrorKind::Usage, "more than one model part; upload one glTF per job");
        s.input = std::move(p.data);
        have_model = true;
        if (!p.filename.empty() && !req.has_param("name")) s.options.name = safe_label(p.filename, "upload.glb");
      } else if (p.name == "anatomy") {
        if (have_anatomy) fail(ErrorKind::Usage, "more than one anatomy part");
        anatomy.manifest = std::move(p.data);
        have_anatomy = true;
      } else if (p.name == "mesh") {
        const std::string key = mesh_key(p.filename);
        if (key.empty())
          fail(ErrorKind::Usage, "mesh part '" + shown(p.filename) + "': give each mesh part the relative path the " +
                                     "manifest names it by as its file name (letters, digits, . _ - /; no ..)");
        if (anatomy.meshes.count(key)) fail(ErrorKind::Usage, "mesh part " + key + " is uploaded twice");
        anatomy.meshes[key] = std::move(p.data);
      } else if (p.name == "options") {
        if (options_json) fail(ErrorKind::Usage, "more than one options part");
        try {
          parsed = nlohmann::json::parse(p.data);
        } catch (const std::exception&) {
          fail(ErrorKind::Usage, "the options part is not valid JSON");
        }
        options_json = &parsed;
      } else {
        fail(ErrorKind::Usage, "unknown part '" + shown(p.name) + "'; parts: model, anatomy, mesh, options");
      }
    }
    if (!have_model) fail(ErrorKind::Usage, "no model part: upload the glTF as the part named model");
    if (!have_anatomy && !anatomy.meshes.empty()) fail(ErrorKind::Usage, "mesh parts without an anatomy part");
    const std::string name = s.options.name;
    s.options = parse_job_options(req.params, options_json, config.max_resolution);
    if (!req.has_param("name") && !(options_json && options_json->contains("name"))) s.options.name = name;
    if (have_anatomy) s.anatomy = std::move(anatomy);
  }

  void web(const Request& req, Response& res) {
    if (req.path == "/v1" || req.path.rfind("/v1/", 0) == 0)
      return reply_error(res, 404, "not_found", "no API route " + req.method + " " + shown(req.path));
    std::string redirect;
    const auto file = find_static_file(config.web_root, req.path, redirect);
    if (!redirect.empty()) {
      res.status = 301;
      res.set_header("Location", redirect);
      return;
    }
    if (file) {
      res.status = 200;
      if (file->bytes.empty()) return res.set_content("", file->content_type.c_str());
      // Sent as a sized content provider, which httplib writes as it is: a body given to set_content is
      // compressed on every request, brotli at its highest quality when the browser offers br, which takes
      // seconds for three.js (1.4 MB) on a busy machine and stalls the page's load.
      auto bytes = std::make_shared<std::string>(std::move(file->bytes));
      res.set_content_provider(bytes->size(), file->content_type,
                               [bytes](size_t offset, size_t length, httplib::DataSink& sink) {
                                 return sink.write(bytes->data() + offset, length);
                               });
      return;
    }
    if (req.path == "/")
      return reply_json(res, 200,
                        {{"service", "aiw"},
                         {"api", "/v1/binds"},
                         {"health", "/healthz"},
                         {"ready", "/readyz"},
                         {"metrics", "/metrics"},
                         {"docs", "docs/service.md"},
                         {"page", "no web page is installed (aiw serve --web-root DIR)"}});
    reply_error(res, 404, "not_found", "no file " + shown(req.path));
  }

  bool authorized(const Request& req, Response& res) {
    if (config.tokens.empty()) return true;
    const bool guarded = req.path.rfind("/v1", 0) == 0 || req.path == "/metrics";
    if (!guarded) return true;
    const std::string header = req.get_header_value("Authorization");
    if (header.empty()) {
      res.set_header("WWW-Authenticate", "Bearer");
      reply_early(res, 401, "unauthorized", "this server needs a token: send Authorization: Bearer <token>");
      return false;
    }
    if (!token_allowed(config.tokens, bearer_token(header))) {
      reply_early(res, 403, "forbidden", "the token is not valid for this server");
      return false;
    }
    return true;
  }
};

}  // namespace

void install_api(httplib::Server& server, JobBackend& backend, Metrics& metrics, const ApiConfig& config) {
  auto api = std::make_shared<Api>(backend, metrics, config);
  const int threads = config.http_threads;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(size_t(threads)); };
  server.set_read_timeout(10, 0);  // each read of the request line, headers and body
  server.set_write_timeout(30, 0);
  server.set_keep_alive_timeout(5);
  server.set_keep_alive_max_count(100);
  server.set_payload_max_length(size_t(config.max_upload_bytes + api->drain_bytes()) + (size_t(1) << 20));
  // curl and others ask before sending a large body: answer 413 (or 415) then, not after it arrived.
  server.set_expect_100_continue_handler([api](const Request& req, Response& res) {
    const std::string len = req.get_header_value("Content-Length");
    if (!len.empty() && std::strtoull(len.c_str(), nullptr, 10) > api->config.max_upload_bytes) {
      reply_early(res, 413, "too_large", api->too_large_message());
      return 413;
    }
    if (!api->authorized(req, res)) return res.status;
    return 100;
  });
  server.set_pre_routing_handler([api](const Request& req, Response& res) {
    return api->authorized(req, res) ? httplib::Server::HandlerResponse::Unhandled
                                     : httplib::Server::HandlerResponse::Handled;
  });
  server.set_logger([api](const Request& req, const Response& res) {
    if (!req.method.empty()) api->metrics.request(res.status);  // not the leftovers of a refused body
  });
  server.set_exception_handler([](const Request&, Response& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {}
    reply_error(res, 500, "internal", "internal error: " + what);
  });
  server.set_error_handler(httplib::Server::HandlerWithResponse([](const Request&, Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const int s = res.status;
    reply_error(res, s,
                s == 413   ? "too_large"
                : s == 404 ? "not_found"
                : s == 405 ? "method_not_allowed"
                           : "bad_request",
                s == 413 ? "the upload is larger than this server's limit"
                         : "the request could not be served (HTTP " + std::to_string(s) + ")");
    return httplib::Server::HandlerResponse::Handled;
  }));

  server.Get("/healthz", [](const Request&, Response& res) { reply_json(res, 200, {{"status", "ok"}}); });
  server.Get("/readyz", [api](const Request&, Response& res) {
    std::string why;
    if (api->backend.ready(why))
      reply_json(res, 200, {{"ready", true}});
    else
      reply_error(res, 503, "not_ready", why);
  });
  server.Get("/metrics", [api](const Request&, Response& res) {
    res.set_content(api->metrics.render(api->backend.gauges()), "text/plain; version=0.0.4");
  });
  server.Post("/v1/binds", [api](const Request& req, Response& res, const httplib::ContentReader& reader) {
    api->submit(req, res, reader);
  });
  server.Get(R"(/v1/binds/([^/]+))", [api](const Request& req, Response& res) { api->status(req, res); });
  server.Delete(R"(/v1/binds/([^/]+))", [api](const Request& req, Response& res) { api->cancel(req, res); });
  install_page_routes(server, api->backend, api->config);  // the web page's compare and limits
  server.Get(R"(/v1/binds/([^/]+)/(result|report|preview\.png|input))",
             [api](const Request& req, Response& res) { api->artifact(req, res); });
  server.Get(R"(/.*)", [api](const Request& req, Response& res) { api->web(req, res); });
}

}  // namespace aiw
