#include "service/page_routes.hpp"

#include <httplib.h>

#include "core/error.hpp"
#include "pipeline/compare.hpp"
#include "service/backend.hpp"
#include "service/http_api.hpp"
#include "service/job_id.hpp"

namespace aiw {
namespace {

void reply(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(2) + "\n", "application/json");
}

void reply_error(httplib::Response& res, int status, const std::string& code, const std::string& message) {
  reply(res, status, {{"error", {{"code", code}, {"message", message}}}});
}

bool had_weights(const GltfDocument& doc) {
  for (const auto& p : doc.primitives)
    if (p.original_influences > 0) return true;
  return false;
}

// The compare figures of a done job, or an error answer.
void compare(JobBackend& backend, const std::string& id, httplib::Response& res) {
  const auto view = is_job_id(id) ? backend.find(id) : std::nullopt;
  if (!view)
    return reply_error(res, 404, "not_found", "no job " + id.substr(0, 40) + " (unknown, or its results expired)");
  if (view->record.state != JobState::Done)
    return reply_error(
        res, 409, "not_done",
        "the job is " + std::string(state_name(view->record.state)) + "; it has figures to compare once it is done");
  const auto input = backend.artifact(id, Artifact::Input);
  const auto result = backend.artifact(id, Artifact::Result);
  if (!input || !result) return reply_error(res, 404, "not_found", "the job's upload or result is gone (expired)");
  const std::string name = view->record.options.value("name", "upload.glb");
  const GltfDocument a = load_gltf_bytes(*input, name);
  if (!had_weights(a))
    return reply_error(res, 404, "no_weights",
                       name + " had no weights of its own (no JOINTS_0/WEIGHTS_0): nothing to compare with");
  const GltfDocument b = load_gltf_bytes(*result, "the result");
  const CompareOptions options;
  nlohmann::json j = compare_weights(a, b, options).to_json();
  j["a"] = name;
  j["b"] = "the result";
  j["poses"] = options.poses;
  j["max_angle_degrees"] = options.max_angle_degrees;
  j["seed"] = options.seed;
  reply(res, 200, j);
}

nlohmann::json limits(const ApiConfig& config) {
  const BindOptions d;
  auto range = [](auto def, auto lo, auto hi) { return nlohmann::json{{"default", def}, {"min", lo}, {"max", hi}}; };
  return {{"max_resolution", config.max_resolution},
          {"max_upload_mib", config.max_upload_bytes >> 20},
          {"options",
           {{"resolution", range(d.resolution, 8, config.max_resolution)},
            {"max-influences", range(d.weights.max_influences, 1, 8)},
            {"alpha", range(d.weights.alpha, 0.0, 1.0)},
            {"prune", range(d.weights.prune, 0.0, 0.99)}}}};
}

}  // namespace

void install_page_routes(httplib::Server& server, JobBackend& backend, const ApiConfig& config) {
  server.Get(R"(/v1/binds/([^/]+)/compare)", [&backend](const httplib::Request& req, httplib::Response& res) {
    try {
      compare(backend, req.matches[1], res);
    } catch (const Error& e) {
      reply_error(res, 422, "bad_input", e.what());
    }
  });
  const nlohmann::json answer = limits(config);
  server.Get("/v1/limits", [answer](const httplib::Request&, httplib::Response& res) { reply(res, 200, answer); });
}

}  // namespace aiw
