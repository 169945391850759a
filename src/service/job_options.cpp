#include "service/job_options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "rig/joint_map.hpp"

namespace aiw {
namespace {

const std::vector<std::string> kKeys = {
    "resolution",     "weights",        "facing",          "visibility",    "chain-handover",
    "alpha",          "max-influences", "prune",           "neighbors",     "include-joints",
    "exclude-joints", "disable-rules",  "chain-sharpness", "end-sharpness", "verify",
    "preview",        "name",           "anatomy",         "rig",           "map"};

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  fail(ErrorKind::Usage, "option " + key + ": " + what);
}

std::string allowed_list() {
  std::string s;
  for (const auto& k : kKeys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

void check_known(const std::string& key) {
  if (std::find(kKeys.begin(), kKeys.end(), key) != kKeys.end()) return;
  if (key == "threads" || key == "device") bad(key, "is set by the server (aiw serve --" + key + "), not per job");
  std::string hint;
  std::string dashed = key;
  std::replace(dashed.begin(), dashed.end(), '_', '-');
  if (dashed != key && std::find(kKeys.begin(), kKeys.end(), dashed) != kKeys.end())
    hint = " (did you mean " + dashed + "?)";
  fail(ErrorKind::Usage, "unknown option '" + key.substr(0, 60) + "'" + hint + "; options: " + allowed_list());
}

// A value as text: a JSON string or number as written, else an error.
std::string text_of(const std::string& key, const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (key == "map" && v.is_object()) return v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return v.dump();
  bad(key, "must be a string or a number, not " + std::string(v.type_name()));
}

long long integer(const std::string& key, const std::string& s, long long lo, long long hi) {
  long long x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty())
    bad(key, "'" + s.substr(0, 40) + "' is not an integer");
  if (x < lo || x > hi) bad(key, std::to_string(x) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return x;
}

double real(const std::string& key, const std::string& s, double lo, double hi) {
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(x))
    bad(key, "'" + s.substr(0, 40) + "' is not a number");
  if (x < lo || x > hi) bad(key, s + " is outside " + nlohmann::json(lo).dump() + ".." + nlohmann::json(hi).dump());
  return x;
}

bool boolean(const std::string& key, const std::string& s) {
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  bad(key, "'" + s.substr(0, 40) + "' is not true or false");
}

std::vector<std::string> globs(const std::string& key, const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    size_t start = 0;
    while (start <= item.size()) {
      const size_t comma = std::min(item.find(',', start), item.size());
      const std::string g = item.substr(start, comma - start);
      if (!g.empty()) out.push_back(g);
      start = comma + 1;
    }
  }
  if (out.size() > 1000) bad(key, "more than 1000 patterns");
  for (const auto& g : out)
    if (g.size() > 256) bad(key, "a pattern is longer than 256 characters");
  return out;
}

// anatomy, rig and map (the fit's options, aiw bind --anatomy auto --rig --map).
void apply_anatomy(JobOptions& o, const std::string& key, const std::string& s) {
  if (key == "anatomy") {
    if (s != "none" && s != "auto")
      bad(key, "must be none or auto (a manifest is uploaded as the multipart part 'anatomy' with its meshes)");
    o.anatomy = s;
  } else if (key == "rig") {
    const auto& presets = rig_preset_names();
    if (s != "auto" && s != "hierarchy" && std::find(presets.begin(), presets.end(), s) == presets.end()) {
      std::string list = "auto, hierarchy";
      for (const auto& p : presets) list += ", " + p;
      bad(key, "'" + s.substr(0, 40) + "' is not a rig; use one of " + list);
    }
    o.rig = s;
  } else if (key == "map") {
    if (s.size() > (64u << 10)) bad(key, "is longer than 64 KiB");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(s);
    } catch (const std::exception&) {
      bad(key, "is not JSON; give a joint map {\"aiw_joint_map\": 1, \"joints\": {\"<role>\": \"<joint>\"}}");
    }
    if (!j.is_object()) bad(key, "must be a JSON object {\"aiw_joint_map\": 1, \"joints\": {...}}");
    o.map = j.dump();
  }
}

void apply(JobOptions& o, const std::string& key, const std::vector<std::string>& values, int max_resolution) {
  if (key == "include-joints" || key == "exclude-joints") {
    (key[0] == 'i' ? o.bind.joints.include : o.bind.joints.exclude) = globs(key, values);
    return;
  }
  if (key == "disable-rules") {  // rig/rig_rules.hpp; the names are checked there
    o.disabled_rules = globs(key, values);
    disable_rig_rules(o.bind.joints.rules, o.disabled_rules);
    return;
  }
  if (values.size() != 1) bad(key, "takes one value");
  const std::string& s = values[0];
  if (key == "resolution") {
    o.bind.resolution = int(integer(key, s, 8, 2048));
    if (o.bind.resolution > max_resolution)
      bad(key, std::to_string(o.bind.resolution) + " is above this server's limit of " +
                   std::to_string(max_resolution) + " (aiw serve --max-resolution)");
  } else if (key == "weights") {
    if (!parse_weight_method(s, o.bind.weights.method)) bad(key, "must be auto, heat or eq2");
  } else if (key == "facing") {
    o.bind.weights.facing = real(key, s, 0.0, 100.0);
  } else if (key == "visibility") {
    o.bind.weights.visibility = boolean(key, s);
  } else if (key == "chain-handover") {
    o.bind.weights.chain_handover = real(key, s, 0.0, 1.0);
  } else if (key == "alpha") {
    o.bind.weights.alpha = real(key, s, 0.0, 1.0);
  } else if (key == "max-influences") {
    o.bind.weights.max_influences = int(integer(key, s, 1, 8));
  } else if (key == "prune") {
    o.bind.weights.prune = real(key, s, 0.0, 0.99);
  } else if (key == "neighbors") {
    o.bind.neighbors = int(integer(key, s, 6, 26));
    if (o.bind.neighbors != 6 && o.bind.neighbors != 26) bad(key, "must be 6 or 26");
  } else if (key == "chain-sharpness") {
    o.bind.joints.rules.chain_power = real(key, s, 1.0, 64.0);
  } else if (key == "end-sharpness") {
    o.bind.joints.rules.end_power = real(key, s, 1.0, 64.0);
  } else if (key == "verify") {
    o.verify = boolean(key, s);
  } else if (key == "preview") {
    if (s != "auto" && s != "true" && s != "false") bad(key, "must be auto, true or false");
    o.preview = s;
  } else if (key == "name") {
    o.name = safe_label(s, "upload.glb");
  } else {
    apply_anatomy(o, key, s);
  }
}

// With anatomy auto only: rig and map shape the fit, and a bind without one would ignore them.
void check_anatomy(const JobOptions& o) {
  if (o.anatomy == "auto") return;
  if (o.rig != "auto") bad("rig", "names the joints for anatomy=auto; add anatomy=auto or leave rig out");
  if (!o.map.empty()) bad("map", "maps the joints for anatomy=auto; add anatomy=auto or leave map out");
}

}  // namespace

std::string safe_label(const std::string& name, const std::string& fallback) {
  std::string out;
  for (char c : name.substr(0, 100))
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  if (out.empty() || out[0] == '.') out = fallback;
  return out;
}

nlohmann::json JobOptions::to_json() const {
  return {{"resolution", bind.resolution},
          {"weights", weight_method_name(bind.weights.method)},
          {"facing", bind.weights.facing},
          {"visibility", bind.weights.visibility},
          {"chain-handover", bind.weights.chain_handover},
          {"alpha", bind.weights.alpha},
          {"max-influences", bind.weights.max_influences},
          {"prune", bind.weights.prune},
          {"neighbors", bind.neighbors},
          {"include-joints", bind.joints.include},
          {"exclude-joints", bind.joints.exclude},
          {"disable-rules", disabled_rules},
          {"chain-sharpness", bind.joints.rules.chain_power},
          {"end-sharpness", bind.joints.rules.end_power},
          {"verify", verify},
          {"preview", preview},
          {"name", name},
          {"anatomy", anatomy},
          {"rig", rig},
          {"map", map.empty() ? nlohmann::json() : nlohmann::json::parse(map)}};
}

JobOptions parse_job_options(const std::multimap<std::string, std::string>& params, const nlohmann::json* object,
                             int max_resolution) {
  JobOptions o;
  std::set<std::string> seen;
  for (auto it = params.begin(); it != params.end(); it = params.upper_bound(it->first)) {
    const std::string& key = it->first;
    check_known(key);
    if (params.count(key) > 1) bad(key, "is given more than once");
    seen.insert(key);
    apply(o, key, {it->second}, max_resolution);
  }
  if (object && !object->is_null()) {
    if (!object->is_object())
      fail(ErrorKind::Usage, "the options part must be a JSON object {\"resolution\": 128, ...}");
    for (const auto& [key, value] : object->items()) {
      check_known(key);
      if (seen.count(key)) bad(key, "is given both as a query parameter and in the options part");
      if (key == "map" && value.is_null()) continue;  // to_json's "no map"
      std::vector<std::string> values;
      if (value.is_array() && (key == "include-joints" || key == "exclude-joints" || key == "disable-rules")) {
        for (const auto& v : value) values.push_back(text_of(key, v));
      } else {
        values.push_back(text_of(key, value));
      }
      apply(o, key, values, max_resolution);
    }
  }
  check_anatomy(o);
  return o;
}

JobOptions job_options_from_json(const nlohmann::json& object, int max_resolution) {
  return parse_job_options({}, &object, max_resolution);
}

}  // namespace aiw
