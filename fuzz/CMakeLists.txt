# libFuzzer targets for what `aiw serve` parses from strangers (fuzz/README.md): clang only, built with
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DAIW_FUZZ=ON && cmake --build build-fuzz --target aiw_fuzz
# The loaders (src/core, src/io, src/rig and the pre-voxel bind stages) are compiled again here, with
# AddressSanitizer, UndefinedBehaviorSanitizer (every report aborts) and libFuzzer's coverage; nothing
# else of aiw (Vulkan, render, service) is built for them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AIW_FUZZ needs clang and libFuzzer (Debian: clang-14 libfuzzer-14-dev): "
                      "CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DAIW_FUZZ=ON")
endif()
set(AIW_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

file(GLOB AIW_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/io/*.cpp
     ${CMAKE_SOURCE_DIR}/src/rig/*.cpp ${CMAKE_SOURCE_DIR}/src/cpu/*.cpp)
# weld_skin (the "weld vertices" stage), the groups of skins it welds (skin_groups) and what its file links
# to; backend.cpp is left out: it chooses the Vulkan backend too, and the targets bring their own backend
# (fuzz_backend.hpp).
foreach(f bind_stages sampling sources skin_groups chain_weights end_blends candidate_tail candidates_choice
          bone_visibility chain_handover heat_candidates)
  list(APPEND AIW_FUZZ_LIB_SOURCES ${CMAKE_SOURCE_DIR}/src/pipeline/${f}.cpp)
endforeach()
add_library(aiw_fuzz_lib STATIC ${AIW_FUZZ_LIB_SOURCES})
target_include_directories(aiw_fuzz_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_include_directories(aiw_fuzz_lib SYSTEM PUBLIC ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(aiw_fuzz_lib PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads Eigen3::Eigen)
target_compile_definitions(aiw_fuzz_lib PUBLIC GLM_FORCE_XYZW_ONLY AIW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(aiw_fuzz_lib PUBLIC ${AIW_FUZZ_SANITIZERS} -g PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(aiw_fuzz_lib PUBLIC -fsanitize=address,undefined)

add_custom_target(aiw_fuzz)
foreach(target fuzz_gltf fuzz_anatomy)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE aiw_fuzz_lib)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(aiw_fuzz ${target})
endforeach()
