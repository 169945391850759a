// --candidates auto (candidates_choice.hpp).
#include "pipeline/candidates_choice.hpp"

#include <algorithm>

namespace aiw {

CandidatesChoice choose_candidates(int option, size_t bones, int max_influences, int joint_sets, bool heat) {
  if (option == 0) return {0, "--candidates 0: every bone's field"};
  if (joint_sets > 1)
    return {0, "skins with " + std::to_string(joint_sets) +
                   " different joint sets (a vertex takes only its own skin's bones): every bone's field"};
  if (option > 0)
    return {size_t(option) < bones ? option : 0,
            size_t(option) < bones ? "--candidates " + std::to_string(option) + ": the K nearest bones per voxel"
                                   : "--candidates " + std::to_string(option) + " is not below the " +
                                         std::to_string(bones) + " bones: every bone's field"};
  const int k = std::max(heat ? kAutoHeatCandidates : kAutoCandidates, max_influences);
  const size_t from = heat ? kAutoHeatCandidatesFromBones : kAutoCandidatesFromBones;
  const std::string how = heat ? "auto (heat weights): " : "auto (Eq. 2): ";
  if (bones >= from && size_t(k) < bones)
    return {k, how + std::to_string(bones) + " bones, at least " + std::to_string(from) + ": the " + std::to_string(k) +
                   " nearest bones per voxel"};
  return {0, how + std::to_string(bones) + " bones, fewer than " + std::to_string(from) + ": every bone's field"};
}

}  // namespace aiw
