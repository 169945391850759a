// A service job as the API shows it and the stores keep it: state, progress, timings, warnings and, for
// a failure, the CLI's message and exit-code class. Shared by the embedded server and the Redis mode.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace aiw {

enum class JobState { Queued, Running, Done, Failed, Cancelled };
const char* state_name(JobState s);  // queued | running | done | failed | cancelled
std::optional<JobState> parse_state(const std::string& name);
inline bool is_final(JobState s) { return s == JobState::Done || s == JobState::Failed || s == JobState::Cancelled; }

// Why a job failed, in the API's terms.
struct JobFailure {
  std::string code;     // bad_options | bad_input | cannot_bind | output | device | internal | timeout | worker_lost
  std::string message;  // the CLI's message
  int exit_code = 70;   // what `aiw bind` exits with for the same failure
};
// The failure of a bind job that ended with `kind` (Cancelled is not a failure and not mapped here).
JobFailure failure_of(ErrorKind kind, const std::string& message);
// The HTTP status that answers for a failure code (422 for a file the bind cannot use, 507 device, ...).
int http_status_of(const std::string& failure_code);

struct JobRecord {
  std::string id;
  JobState state = JobState::Queued;
  uint64_t seq = 0;                               // order of acceptance (the queue's order after a restart)
  std::string stage;                              // the running stage ("skin 0: anatomic distance for 22 bones ...")
  double fraction = 0;                            // of that stage, 0..1
  double created = 0, started = 0, finished = 0;  // Unix seconds; 0: not yet
  int attempts = 0;                               // times a worker started it (a restart or a lost worker re-runs it)
  std::string worker;                             // who runs or ran it
  nlohmann::json options;                         // JobOptions::to_json
  bool anatomy = false;                           // uploaded with an anatomy manifest
  uint64_t input_bytes = 0, result_bytes = 0;
  bool has_preview = false;
  std::string idempotency_key;
  std::vector<std::string> warnings;
  std::optional<JobFailure> failure;
  double bind_seconds = 0;  // the bind job's own wall time

  // Everything, for the stores (from_json reads it back; throws on a record that is not one).
  nlohmann::json to_json() const;
  static JobRecord from_json(const nlohmann::json& j);
  // What GET /v1/binds/{id} answers: the stored fields, the queue position (-1: not queued) and timings.
  nlohmann::json api_json(int position, double now) const;
};

double unix_now();

}  // namespace aiw
