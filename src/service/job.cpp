#include "service/job.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace aiw {

const char* state_name(JobState s) {
  switch (s) {
    case JobState::Queued: return "queued";
    case JobState::Running: return "running";
    case JobState::Done: return "done";
    case JobState::Failed: return "failed";
    case JobState::Cancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> parse_state(const std::string& name) {
  for (JobState s : {JobState::Queued, JobState::Running, JobState::Done, JobState::Failed, JobState::Cancelled})
    if (name == state_name(s)) return s;
  return std::nullopt;
}

JobFailure failure_of(ErrorKind kind, const std::string& message) {
  switch (kind) {
    case ErrorKind::Usage: return {"bad_options", message, int(kind)};
    case ErrorKind::Input: return {"bad_input", message, int(kind)};
    case ErrorKind::Bind: return {"cannot_bind", message, int(kind)};
    case ErrorKind::Output: return {"output", message, int(kind)};
    case ErrorKind::Device: return {"device", message, int(kind)};
    case ErrorKind::Cancelled: return {"cancelled", message, int(kind)};
    case ErrorKind::Internal: break;
  }
  return {"internal", message, int(ErrorKind::Internal)};
}

int http_status_of(const std::string& code) {
  if (code == "bad_options") return 400;
  if (code == "bad_input" || code == "cannot_bind") return 422;
  if (code == "device") return 507;
  if (code == "cancelled") return 409;
  if (code == "timeout") return 504;
  return 500;  // output, internal, worker_lost
}

double unix_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

nlohmann::json JobRecord::to_json() const {
  nlohmann::json j = {{"id", id},
                      {"status", state_name(state)},
                      {"seq", seq},
                      {"stage", stage},
                      {"fraction", fraction},
                      {"created", created},
                      {"started", started},
                      {"finished", finished},
                      {"attempts", attempts},
                      {"worker", worker},
                      {"options", options},
                      {"anatomy", anatomy},
                      {"input_bytes", input_bytes},
                      {"result_bytes", result_bytes},
                      {"has_preview", has_preview},
                      {"idempotency_key", idempotency_key},
                      {"warnings", warnings},
                      {"bind_seconds", bind_seconds}};
  if (failure) j["error"] = {{"code", failure->code}, {"message", failure->message}, {"exit_code", failure->exit_code}};
  return j;
}

JobRecord JobRecord::from_json(const nlohmann::json& j) {
  JobRecord r;
  r.id = j.at("id").get<std::string>();
  const auto st = parse_state(j.at("status").get<std::string>());
  if (!st) throw std::runtime_error("unknown job state " + j.at("status").dump());
  r.state = *st;
  r.seq = j.value("seq", uint64_t(0));
  r.stage = j.value("stage", "");
  r.fraction = j.value("fraction", 0.0);
  r.created = j.value("created", 0.0);
  r.started = j.value("started", 0.0);
  r.finished = j.value("finished", 0.0);
  r.attempts = j.value("attempts", 0);
  r.worker = j.value("worker", "");
  r.options = j.value("options", nlohmann::json::object());
  r.anatomy = j.value("anatomy", false);
  r.input_bytes = j.value("input_bytes", uint64_t(0));
  r.result_bytes = j.value("result_bytes", uint64_t(0));
  r.has_preview = j.value("has_preview", false);
  r.idempotency_key = j.value("idempotency_key", "");
  r.warnings = j.value("warnings", std::vector<std::string>{});
  r.bind_seconds = j.value("bind_seconds", 0.0);
  if (j.contains("error"))
    r.failure = JobFailure{j["error"].value("code", "internal"), j["error"].value("message", ""),
                           j["error"].value("exit_code", 70)};
  return r;
}

nlohmann::json JobRecord::api_json(int position, double now) const {
  nlohmann::json j = {{"id", id},
                      {"status", state_name(state)},
                      {"stage", stage},
                      {"fraction", fraction},
                      {"position", position >= 0 ? nlohmann::json(position) : nlohmann::json()},
                      {"attempts", attempts},
                      {"worker", worker},
                      {"options", options},
                      {"anatomy", anatomy},
                      {"input_bytes", input_bytes},
                      {"warnings", warnings}};
  nlohmann::json t = {{"created", created}};
  const double queued_until = started > 0 ? started : (state == JobState::Queued ? now : finished);
  t["queued_seconds"] = std::max(0.0, queued_until - created);
  if (started > 0) {
    t["started"] = started;
    t["running_seconds"] = std::max(0.0, (finished > 0 ? finished : now) - started);
  }
  if (finished > 0) t["finished"] = finished;
  if (bind_seconds > 0) t["bind_seconds"] = bind_seconds;
  j["timings"] = t;
  if (state == JobState::Done) {
    j["result_bytes"] = result_bytes;
    j["links"] = {{"result", "/v1/binds/" + id + "/result"}, {"report", "/v1/binds/" + id + "/report"}};
    if (has_preview) j["links"]["preview"] = "/v1/binds/" + id + "/preview.png";
  }
  if (failure) j["error"] = {{"code", failure->code}, {"message", failure->message}, {"exit_code", failure->exit_code}};
  return j;
}

}  // namespace aiw
