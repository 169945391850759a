// The bind options of a service job: the names, defaults and limits of `aiw bind`'s options (without
// the dashes in front), from an upload's query parameters or its JSON "options" part, checked strictly:
// an unknown key, a value that does not parse or lies out of range is an aiw::Error(Usage) naming it
// (HTTP 400). Resources (threads, device) are the server's, not the client's.
//
//   resolution (8..2048, and at most the server's --max-resolution; 256)  weights (auto | heat | eq2; auto)
//   alpha (0..1; 0.7)  disable-rules, chain-sharpness, end-sharpness (as aiw bind's)
//   max-influences (1..8; 4)  prune (0..0.99; 0.1)  neighbors (6 | 26; 26)
//   include-joints, exclude-joints (comma-separated globs, or a JSON array)  verify (false)
//   preview (auto | true | false; auto: when the worker has a Vulkan device)  name (the upload's file name)
//   anatomy (none | auto: fit the full-body template first, as `aiw bind --anatomy auto`; a manifest is
//   uploaded as a part instead)  rig (auto | hierarchy | a name preset) and map (a joint map's JSON), both
//   only with anatomy auto
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/bind.hpp"

namespace aiw {

struct JobOptions {
  BindOptions bind;  // resolution, neighbors, weights, joints (threads and gpu are the worker's)
  bool verify = false;
  std::string preview = "auto";
  std::string name = "upload.glb";          // the input's label in messages and the report (letters, digits, . _ -)
  std::vector<std::string> disabled_rules;  // "disable-rules", as given (bind.joints.rules has them applied)
  std::string anatomy = "none";             // "auto": the template fitted into the upload (docs/anatomy-fit.md)
  std::string rig = "auto";                 // with anatomy auto: aiw bind --rig
  std::string map;                          // with anatomy auto: a joint map's JSON text (aiw bind --map), or ""

  nlohmann::json to_json() const;  // every key, as parse_job_options reads them back
};

// The options from string values (query parameters; a key given twice is an error) and/or a JSON
// object (an "options" part; may be null). A key in both is an error.
JobOptions parse_job_options(const std::multimap<std::string, std::string>& params, const nlohmann::json* object,
                             int max_resolution);
// The options a job was stored with (to_json's output), checked again.
JobOptions job_options_from_json(const nlohmann::json& object, int max_resolution);

// The upload's name made safe as a label: only [A-Za-z0-9._-] (others become '_'), at most 100 characters,
// never empty or starting with '.'.
std::string safe_label(const std::string& name, const std::string& fallback);

}  // namespace aiw
