cmake_minimum_required(VERSION 3.25)
project(aiw VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No fused multiply-add contraction: the CPU reference must give the same bits on every x86-64 build.
add_compile_options(-Wall -Wextra -ffp-contract=off)

option(AIW_BUILD_TESTS "Build the Catch2 test suite" ON)
option(AIW_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(AIW_WERROR "Treat compiler warnings as errors (scripts/test.sh, CI)" OFF)
option(AIW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test_sanitize.sh)" OFF)
option(AIW_FUZZ "Also define the libFuzzer targets of fuzz/ (clang only; fuzz/README.md)" OFF)
if(AIW_WERROR)
  add_compile_options(-Werror)
  # GCC 12 reports -Wrestrict on std::string concatenation inlined at -O3 (GCC bug 105329, a false
  # positive in libstdc++ itself); it stays a warning so such code still builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-error=restrict)
  endif()
endif()
if(AIW_SANITIZE)
  # Any undefined behaviour aborts (no recovery), so a test that hits it fails.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# In the sanitizer build every program keeps the libraries it opens loaded until exit, so that leak
# reports of the Vulkan driver and layers name their library (cmake/sanitize_keep_libraries.cpp).
function(aiw_keep_libraries_loaded target)
  if(AIW_SANITIZE)
    target_sources(${target} PRIVATE ${CMAKE_SOURCE_DIR}/cmake/sanitize_keep_libraries.cpp)
    target_link_options(${target} PRIVATE -Wl,--export-dynamic-symbol=dlclose)
  endif()
endfunction()

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the heat weights' sparse Cholesky (Debian libeigen3-dev)

# tinygltf (Debian's libtinygltf-dev ships only the header) and its stb dependencies.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

file(GLOB_RECURSE AIW_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/cpu/*.cpp
  ${CMAKE_SOURCE_DIR}/src/io/*.cpp ${CMAKE_SOURCE_DIR}/src/rig/*.cpp
  ${CMAKE_SOURCE_DIR}/src/pipeline/*.cpp ${CMAKE_SOURCE_DIR}/src/anatomy/*.cpp
  ${CMAKE_SOURCE_DIR}/src/vk/*.cpp ${CMAKE_SOURCE_DIR}/src/gpu/*.cpp ${CMAKE_SOURCE_DIR}/src/render/*.cpp)
add_library(aiw_lib STATIC ${AIW_LIB_SOURCES})
target_include_directories(aiw_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_include_directories(aiw_lib SYSTEM PUBLIC ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(aiw_lib PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads Eigen3::Eigen)
target_compile_definitions(aiw_lib PUBLIC GLM_FORCE_XYZW_ONLY AIW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# ---- Vulkan layer (src/vk), kernels' host code (src/gpu) and shaders (shaders/*.comp, *.vert, *.frag) -------
# aiw_embed_shaders(TARGET NAMESPACE REGISTRY SHADER...) compiles each shader at build time to SPIR-V in a
# header <build>/shaders/<name>.h (array <name>_spv) and generates the registry <build>/<REGISTRY>.hpp/.cpp:
# one function `ShaderCode <name>()` per shader in NAMESPACE, so <name> must be unique across the three
# extensions. Shaders include from shaders/include/ and src/ (core/shared_constants.h, the constants and
# record layouts that C++ and GLSL share). Nothing generated lands in the source tree.
find_package(Vulkan REQUIRED)
find_program(AIW_GLSLANG glslangValidator REQUIRED)
function(aiw_embed_shaders target namespace registry)
  set(out ${CMAKE_BINARY_DIR}/shaders)
  file(MAKE_DIRECTORY ${out})
  set(headers "")
  set(AIW_REGISTRY_DECLS "")
  set(AIW_REGISTRY_INCLUDES "")
  set(AIW_REGISTRY_DEFS "")
  foreach(shader ${ARGN})
    get_filename_component(shader_name ${shader} NAME_WE)
    get_filename_component(shader_file ${shader} NAME)
    file(RELATIVE_PATH shader_rel ${CMAKE_SOURCE_DIR} ${shader})
    set(header ${out}/${shader_name}.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${AIW_GLSLANG} -V --target-env vulkan1.2 --depfile ${header}.d -I${CMAKE_SOURCE_DIR}/shaders/include
              -I${CMAKE_SOURCE_DIR}/src --vn ${shader_name}_spv -o ${header} ${shader}
      DEPENDS ${shader}
      DEPFILE ${header}.d
      COMMENT "glslangValidator ${shader_file}"
      VERBATIM)
    list(APPEND headers ${header})
    string(APPEND AIW_REGISTRY_DECLS "ShaderCode ${shader_name}();  // ${shader_rel}\n")
    string(APPEND AIW_REGISTRY_INCLUDES "#include \"shaders/${shader_name}.h\"\n")
    string(APPEND AIW_REGISTRY_DEFS
           "ShaderCode ${shader_name}() { return {\"${shader_name}\", ${shader_name}_spv, sizeof(${shader_name}_spv)}; }\n")
  endforeach()
  set(AIW_REGISTRY_NAMESPACE ${namespace})
  set(AIW_REGISTRY_HEADER ${registry}.hpp)
  configure_file(${CMAKE_SOURCE_DIR}/cmake/shader_registry.hpp.in ${CMAKE_BINARY_DIR}/${registry}.hpp @ONLY)
  configure_file(${CMAKE_SOURCE_DIR}/cmake/shader_registry.cpp.in ${CMAKE_BINARY_DIR}/${registry}.cpp @ONLY)
  add_custom_target(${target}_shaders DEPENDS ${headers})
  add_dependencies(${target} ${target}_shaders)
  target_sources(${target} PRIVATE ${CMAKE_BINARY_DIR}/${registry}.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_BINARY_DIR})  # "shaders/<name>.h", "<registry>.hpp"
endfunction()

file(GLOB AIW_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.comp
     ${CMAKE_SOURCE_DIR}/shaders/*.vert ${CMAKE_SOURCE_DIR}/shaders/*.frag)
aiw_embed_shaders(aiw_lib aiw::shaders shaders/registry ${AIW_SHADER_SOURCES})
target_include_directories(aiw_lib PUBLIC ${CMAKE_BINARY_DIR})  # "shaders/registry.hpp" for the tests too
# The Vulkan loader is opened at run time (src/vk/vk_api.cpp), not linked: aiw starts, and binds on
# the CPU, on a machine without libvulkan.so.1. Only the headers are needed to build.
target_link_libraries(aiw_lib PUBLIC Vulkan::Headers ${CMAKE_DL_LIBS})
target_compile_definitions(aiw_lib PUBLIC VK_NO_PROTOTYPES)
# ---- end of the Vulkan block ------------------------------------------------------------------------

# ---- The service (src/service): HTTP API (cpp-httplib, Debian's compiled libcpp-httplib: its pkg-config
# flags must be used, they change the library's types), job queue, Redis mode (hiredis) --------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_path(HIREDIS_INCLUDE_DIR hiredis/hiredis.h REQUIRED)
find_library(HIREDIS_LIBRARY hiredis REQUIRED)
file(GLOB AIW_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/service/*.cpp)
add_library(aiw_service STATIC ${AIW_SERVICE_SOURCES})
target_link_libraries(aiw_service PUBLIC aiw_lib PkgConfig::HTTPLIB ${HIREDIS_LIBRARY})
target_include_directories(aiw_service SYSTEM PUBLIC ${HIREDIS_INCLUDE_DIR})
include(GNUInstallDirs)
target_compile_definitions(aiw_service PRIVATE AIW_WEB_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/aiw/web")

file(GLOB AIW_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
add_executable(aiw ${AIW_APP_SOURCES})
aiw_keep_libraries_loaded(aiw)
target_link_libraries(aiw PRIVATE aiw_service CLI11::CLI11)
install(TARGETS aiw RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aiw/web OPTIONAL)

if(AIW_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  file(GLOB AIW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(aiw_tests ${AIW_TEST_SOURCES})
  aiw_keep_libraries_loaded(aiw_tests)
  target_link_libraries(aiw_tests PRIVATE aiw_service aiw_shoulder_example Catch2::Catch2)
  # Kernels that only the tests use (tests/shaders/), in their own registry "shaders/test_registry.hpp".
  file(GLOB AIW_TEST_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/shaders/*.comp)
  aiw_embed_shaders(aiw_tests aiw::test_shaders shaders/test_registry ${AIW_TEST_SHADERS})
  target_compile_definitions(aiw_tests PRIVATE
    AIW_EXE="$<TARGET_FILE:aiw>"
    AIW_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    AIW_VALIDATOR="${CMAKE_SOURCE_DIR}/tools/validate_gltf.js")
  add_dependencies(aiw_tests aiw)
  # --warn NoTests: a ctest entry whose name Catch cannot match (e.g. a ';' in a test name, which ctest
  # cuts) fails instead of passing with no test run.
  catch_discover_tests(aiw_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} EXTRA_ARGS --warn NoTests)
  include(${CMAKE_SOURCE_DIR}/tests/web/web_tests.cmake)
  # Every function in src/ is short enough to read at once (tools/long_functions.py: at most 80 lines).
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME long_functions COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/long_functions.py
           ${CMAKE_SOURCE_DIR}/src)
  # The README's Layout section names every folder of the tree (tools/check_layout.py).
  add_test(NAME readme_layout COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check_layout.py
           ${CMAKE_SOURCE_DIR})
  # Every C++ file is formatted as .clang-format says (tools/check_format.sh; clang-format-14 from setup.sh).
  find_program(AIW_CLANG_FORMAT clang-format-14)
  if(AIW_CLANG_FORMAT)
    add_test(NAME clang_format COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_format.sh ${CMAKE_SOURCE_DIR})
    set_tests_properties(clang_format PROPERTIES ENVIRONMENT "CLANG_FORMAT=${AIW_CLANG_FORMAT}")
  else()
    message(STATUS "clang-format-14 not found: the clang_format test is left out (scripts/setup.sh installs it)")
  endif()
endif()

if(AIW_BUILD_BENCHMARKS)
  file(GLOB AIW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/*.cpp)
  if(AIW_BENCH_SOURCES)
    add_executable(aiw_bench ${AIW_BENCH_SOURCES})
    target_link_libraries(aiw_bench PRIVATE aiw_lib)
    if(TARGET aiw_tests)  # tests/test_bench.cpp runs it
      target_compile_definitions(aiw_tests PRIVATE AIW_BENCH_EXE="$<TARGET_FILE:aiw_bench>")
      add_dependencies(aiw_tests aiw_bench)
    endif()
  endif()
endif()

# ---- The BodyParts3D shoulder example (examples/shoulder/): aiw_shoulder prepare | build | measure ----
# Its code (shoulder.hpp: joint rules, the animation, the measures) is a library that the tool and the
# tests use. `prepare` (re-making the bundled meshes from the BodyParts3D originals) needs meshoptimizer;
# build and measure do not.
add_library(aiw_shoulder_example STATIC ${CMAKE_SOURCE_DIR}/examples/shoulder/shoulder.cpp)
target_include_directories(aiw_shoulder_example PUBLIC ${CMAKE_SOURCE_DIR}/examples/shoulder)
target_link_libraries(aiw_shoulder_example PUBLIC aiw_lib)
add_executable(aiw_shoulder ${CMAKE_SOURCE_DIR}/examples/shoulder/shoulder_tool.cpp)
target_link_libraries(aiw_shoulder PRIVATE aiw_shoulder_example CLI11::CLI11)
find_package(meshoptimizer QUIET)
if(meshoptimizer_FOUND)
  target_link_libraries(aiw_shoulder PRIVATE meshoptimizer::meshoptimizer)
  target_compile_definitions(aiw_shoulder PRIVATE AIW_HAVE_MESHOPTIMIZER)
endif()

# ---- libFuzzer targets (fuzz/, clang only): the glTF and anatomy loaders under ASan + UBSan ----
if(AIW_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- The full-body anatomy template (data/anatomy/bodyparts3d_fullbody/): aiw_template prepare | joints ----
# `prepare` (re-making the bundled meshes from ../shared/data) needs meshoptimizer; `joints` does not.
add_executable(aiw_template ${CMAKE_SOURCE_DIR}/tools/template_tool.cpp)
target_link_libraries(aiw_template PRIVATE aiw_lib CLI11::CLI11)
if(meshoptimizer_FOUND)
  target_link_libraries(aiw_template PRIVATE meshoptimizer::meshoptimizer)
  target_compile_definitions(aiw_template PRIVATE AIW_HAVE_MESHOPTIMIZER)
endif()
