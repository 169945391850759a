// How many bones the distance stage solves per voxel (--candidates, default auto): every bone's whole field,
// or each voxel's K nearest (cpu/nearest_bones_pruned.hpp, gpu/nearest_bones_gpu.hpp).
//
// The K-nearest solve cannot prune its first K bones (nothing is known ahead of them) and pays for each label
// it keeps, so it is faster than every bone's field only when the rig has several times K bones. With Eq. 2
// (AIW, --weights eq2) auto takes K = 8 (at least --max-influences) from kAutoCandidatesFromBones weighted bones
// in the skin, else every bone: Eq. 2's prune needs the weight of every bone left out, which costs searches
// (candidate_tail.hpp). The heat weights (the default without anatomy) read only each vertex's nearest bones,
// so auto takes K = kAutoHeatCandidates (at least --max-influences) from kAutoHeatCandidatesFromBones bones
// (heat_candidates.hpp). Both thresholds were measured with aiw_bench on one rig with its bones selected by
// --exclude-joints (benchmarks/RESULTS.md sections 12 and 15).
#pragma once
#include <cstddef>
#include <string>

namespace aiw {

constexpr int kCandidatesAuto = -1;                  // --candidates auto
constexpr int kAutoCandidates = 8;                   // K that auto takes
constexpr size_t kAutoCandidatesFromBones = 56;      // bones from which auto takes K (RESULTS.md section 12)
constexpr int kAutoHeatCandidates = 4;               // K that auto takes with the heat weights
constexpr size_t kAutoHeatCandidatesFromBones = 16;  // and from 4 K bones (RESULTS.md section 15)

struct CandidatesChoice {
  int k = 0;           // 0: every bone's field; else the K nearest per voxel
  std::string reason;  // for the report
};

// The solve for `bones` weighted bones: `option` is --candidates (kCandidatesAuto, 0 or K >= max_influences).
// `joint_sets`: how many different joint sets the skins of the group have (SkinGroup::joint_sets). With more
// than one, a vertex may take weight only from its own skin's bones, and the K nearest of all bones could all
// be another skin's (a helmet's skin over the head joint only): every bone's field is solved then, whatever
// the option. `heat`: the bind's weights are the heat weights.
CandidatesChoice choose_candidates(int option, size_t bones, int max_influences, int joint_sets = 1, bool heat = false);

}  // namespace aiw
