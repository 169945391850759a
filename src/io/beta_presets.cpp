// The shipped β presets (see beta_presets.hpp).
#include "io/beta_presets.hpp"

#include <cctype>

#include "io/beta_full_body.hpp"

namespace aiw {
namespace {

// Table 1 of the seed, "seed-table-1".
//
// The seed's table heads four bones (Thorax, Clavicle, Scapula, Humerus) but prints three values
// per row. The text fixes the order ("the parameter between the lateral deltoid and the scapula is
// set to 1", and that row reads 1 1 0), so the printed columns are Clavicle, Scapula, Humerus.
// THORAX IS NOT PRINTED IN THE SEED: it is shipped here as 0 for every muscle (docs/method.md, "Table 1 as printed, and
// how to read it").
BetaPreset make_seed_table_1() {
  BetaPreset p;
  p.name = "seed-table-1";
  p.description =
      "Table 1 of the seed abstract, columns read as Clavicle, Scapula, Humerus (docs/method.md); "
      "Thorax is not printed there and is 0 for every muscle";
  p.bones = {"Thorax", "Clavicle", "Scapula", "Humerus"};
  struct Row {
    const char* muscle;
    double clavicle, scapula, humerus;
  };
  const Row rows[] = {
      {"Anterior deltoid", 1, 1, 0},
      {"Lateral deltoid", 1, 1, 0},
      {"Posterior deltoid", 1, 1, 0},
      {"Biceps brachii (long head)", 1, 1, 0},
      {"Biceps brachii (short head)", 1, 1, 0},
      {"Brachialis", 1, 1, 0},
      {"Triceps", 1, 1, 0},
      {"Pectoralis major", 0, 1, 1},
      {"Trapezius", 0, 1, 1},
      {"Latissimus dorsi", 0, 1, 1},
  };
  p.beta.assign(p.bones.size(), {});
  for (const Row& r : rows) {
    p.muscles.push_back(r.muscle);
    p.beta[0].push_back(0.0);  // Thorax: not printed in the seed
    p.beta[1].push_back(r.clavicle);
    p.beta[2].push_back(r.scapula);
    p.beta[3].push_back(r.humerus);
  }
  return p;
}

const std::vector<BetaPreset>& presets() {
  static const std::vector<BetaPreset> all = {make_seed_table_1(), make_full_body_preset()};
  return all;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<std::string> beta_preset_names() {
  std::vector<std::string> names;
  for (const BetaPreset& p : presets()) names.push_back(p.name);
  return names;
}

const BetaPreset* find_beta_preset(std::string_view name) {
  const std::string wanted = lower(name);
  for (const BetaPreset& p : presets())
    if (lower(p.name) == wanted) return &p;
  return nullptr;
}

std::string anatomy_name_key(std::string_view name) {
  std::string key;
  for (const char c : name) {
    if (c == ' ' || c == '\t' || c == '_' || c == '-' || c == '(' || c == ')') continue;
    key.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return key;
}

}  // namespace aiw
