// Constants that the C++ code and the shaders share: the one place where each is written. C++ includes
// this file as "core/shared_constants.h" (the constants land in namespace aiw as kCamelCase), the
// shaders as "core/shared_constants.h" too (CMake puts src/ on glslang's include path; the same
// constants as UPPER_CASE `const int` / `const uint`). Each line gives the GLSL name, the C++ name and
// the value; what a constant means is said next to it.
//
// Keep this file to plain AIW_SHARED_INT / AIW_SHARED_UINT lines: it is read by two compilers.
#ifndef AIW_CORE_SHARED_CONSTANTS_H
#define AIW_CORE_SHARED_CONSTANTS_H

#ifdef __cplusplus
#include <cstdint>
#define AIW_SHARED_INT(glsl_name, cpp_name, value) \
  namespace aiw {                                  \
  inline constexpr int cpp_name = value;           \
  }
#define AIW_SHARED_UINT(glsl_name, cpp_name, value) \
  namespace aiw {                                   \
  inline constexpr uint32_t cpp_name = value;       \
  }
#else
#define AIW_SHARED_INT(glsl_name, cpp_name, value) const int glsl_name = value;
#define AIW_SHARED_UINT(glsl_name, cpp_name, value) const uint glsl_name = value;
#endif

// ---- Voxelization: vertices snap to a lattice of LATTICE_UNITS points per voxel width (core/grid.hpp) ----
AIW_SHARED_INT(LATTICE_UNITS, kLatticeUnitsPerVoxel, 64)

// ---- Distances (Eq. 1): unsigned 32-bit fixed point (cpu/anatomic_distance.hpp) ----
AIW_SHARED_UINT(DISTANCE_UNITS, kDistanceUnits, 4096u)  // fixed-point units per voxel width
AIW_SHARED_UINT(UNREACHED, kUnreached, 0xFFFFFFFFu)     // the distance of a voxel no path reaches, in results

// ---- The brick relaxation on the GPU (gpu/brick_layout.hpp, gpu/anatomic_distance_gpu.cpp) ----
// Bricks are BRICK^3 voxels; a voxel's slot is brick * BRICK^3 + x + BRICK * (y + BRICK * z).
AIW_SHARED_INT(BRICK, kBrick, 4)
AIW_SHARED_UINT(NOT_TRAVERSABLE, kNotTraversable, 0xFFFFFFFFu)  // slot class of a slot that is no part of the graph
AIW_SHARED_UINT(MIXED, kMixedClasses, 0xFFFFFFFFu)              // brick class of a brick whose voxels differ in class
AIW_SHARED_UINT(NOWHERE, kNowhere, 0xFFFFFFFFu)                 // distance slot of a voxel that is not traversable
AIW_SHARED_UINT(FAR, kFar, 0xFFFFFFFEu)                         // distance of a traversable voxel not reached (yet)
// Workgroup size of the pass kernels (relax, mark): one (brick, bone) entry per invocation.
AIW_SHARED_UINT(ENTRIES_PER_GROUP, kEntriesPerGroup, 32u)
// Words of the relaxation's control buffer.
AIW_SHARED_UINT(CTRL_COUNT, kCtrlCount, 0u)                  // [2]: entries in list half 0 / 1
AIW_SHARED_UINT(CTRL_ARGS, kCtrlArgs, 2u)                    // [2][3]: VkDispatchIndirectCommand for list half 0 / 1
AIW_SHARED_UINT(CTRL_OVERFLOW, kCtrlOverflow, 8u)            // nonzero: a candidate distance reached FAR
AIW_SHARED_UINT(CTRL_UPDATES, kCtrlUpdates, 9u)              // voxel values lowered in the current pass
AIW_SHARED_UINT(CTRL_UPDATES_TOTAL, kCtrlUpdatesTotal, 10u)  // [2]: 64-bit total (lo, hi)
// [2]: 64-bit total of (brick, bone) entries visited after the first pass (lo, hi)
AIW_SHARED_UINT(CTRL_VISITS_TOTAL, kCtrlVisitsTotal, 12u)
AIW_SHARED_UINT(CTRL_HISTORY, kCtrlHistory, 16u)  // [CTRL_HISTORY_WORDS]: list length after each pass of a batch
AIW_SHARED_UINT(CTRL_HISTORY_WORDS, kCtrlHistoryWords, 64u)  // most passes per batch (one history word each)

// ---- The K nearest bones per voxel on the GPU (gpu/nearest_bones_gpu.cpp) ----
AIW_SHARED_UINT(NO_LABEL, kNoLabel, 0xFFFFFFFFu)              // bone word of an empty label slot
AIW_SHARED_UINT(MAX_CANDIDATES_GPU, kMaxCandidatesGpu, 256u)  // largest K the merge kernel takes
// ---- Weights (Eq. 2): influences per vertex, and the GPU's output record (gpu/weights_gpu.cpp) ----
// The most influences a vertex keeps: the slots of JOINTS_0 + JOINTS_1 (--max-influences 1..8).
AIW_SHARED_INT(MAX_INFLUENCES, kMaxInfluences, 8)
// shaders/weights_topk.comp writes per vertex: [count, bone 0..7, weight bits 0..7].
AIW_SHARED_UINT(WEIGHT_RECORD_BONES, kWeightRecordBones, 1u)      // first bone word
AIW_SHARED_UINT(WEIGHT_RECORD_WEIGHTS, kWeightRecordWeights, 9u)  // first weight word (float bits)
AIW_SHARED_UINT(WEIGHT_RECORD_WORDS, kWeightRecordWords, 17u)     // 1 + 2 * MAX_INFLUENCES

// ---- Voxelization on the GPU (gpu/voxelize_gpu.cpp): per-triangle records ----
// shaders/voxelize_boundary.comp (ints): c, axis_count, lo_c, hi_c, the origin voxel o (3), pad; the plane
// (m.xyz, lo, hi); up to 10 axes (a.xyz, lo, hi), all relative to o.
AIW_SHARED_UINT(BOUNDARY_RECORD_WORDS, kBoundaryRecordWords, 64u)  // 8 + 5 + 10 * 5, padded
AIW_SHARED_UINT(BOUNDARY_RECORD_PLANE, kBoundaryRecordPlane, 8u)   // first word of the plane
AIW_SHARED_UINT(BOUNDARY_RECORD_AXES, kBoundaryRecordAxes, 13u)    // first word of the axes
// shaders/voxelize_crossings.comp (ints): the projected vertices (6), heights relative to 64 k0 (3), k0,
// the orientation sign, twice the area.
AIW_SHARED_UINT(CROSSING_RECORD_WORDS, kCrossingRecordWords, 12u)

#undef AIW_SHARED_INT
#undef AIW_SHARED_UINT
#endif
