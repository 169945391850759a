// Tests of the GPU voxelizer (src/gpu/voxelize_gpu.hpp) against its CPU twin (src/cpu/voxelize.hpp):
// the grids must be equal (==) on random triangle soups (degenerate, oversized, duplicated and
// flipped triangles), analytic solids, every bundled rigged model, and a single triangle spanning a
// grid of 200 columns a side (a shader looping over its voxels in one invocation would cross
// lavapipe's 65,535-iteration loop cut). Validation on: any message fails the test.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include "cpu/voxelize.hpp"
#include "gpu/voxelize_gpu.hpp"
#include "io/gltf_io.hpp"
#include "test_gpu_context.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

using namespace aiw;

namespace {

using aiw::test::box_mesh;
using aiw::test::grid_for;
using aiw::test::torus;
using aiw::test::unit_grid;
using aiw::test::uv_sphere;

size_t count_of(const std::vector<VoxelClass>& c, VoxelClass k) { return size_t(std::count(c.begin(), c.end(), k)); }

// How many voxels differ; names the first one that does.
template <class T>
size_t differing_voxels(const GridSpec& grid, const std::vector<T>& gpu, const std::vector<T>& cpu) {
  REQUIRE(gpu.size() == cpu.size());
  size_t differ = 0, first = 0;
  for (size_t i = 0; i < cpu.size(); ++i)
    if (gpu[i] != cpu[i] && differ++ == 0) first = i;
  if (differ) {
    const glm::ivec3 c = grid.coord(int64_t(first));
    UNSCOPED_INFO(differ << " of " << cpu.size() << " voxels differ, the first at (" << c.x << ", " << c.y << ", "
                         << c.z << "): GPU " << int(gpu[first]) << ", CPU " << int(cpu[first]));
  }
  return differ;
}

// The same bricks, cell for cell and bit for bit.
bool same_bricks(const VoxelBricks& a, const VoxelBricks& b) {
  return a.brick_of_cell == b.brick_of_cell && a.cell_of_brick == b.cell_of_brick && a.boundary == b.boundary &&
         a.interior == b.interior;
}

// Compares both entry points with the CPU on one mesh (the skin as bricks against the CPU's bricks and
// the whole-grid voxelize_skin); returns the GPU's skin classes.
std::vector<VoxelClass> require_same(VulkanContext& ctx, const GridSpec& grid, const TriMesh& mesh,
                                     bool occupancy = true) {
  GpuVoxelizeStats stats;
  const VoxelBricks bricks = voxelize_skin_bricks_gpu(ctx, grid, mesh, &stats);
  const std::vector<VoxelClass> gpu = bricks.dense();
  const std::vector<VoxelClass> cpu = voxelize_skin(grid, mesh);
  INFO(stats.summary());
  REQUIRE(gpu.size() == cpu.size());
  REQUIRE(differing_voxels(grid, gpu, cpu) == 0);  // gpu == cpu, without printing whole grids
  REQUIRE(same_bricks(bricks, voxelize_skin_bricks(grid, mesh)));
  if (occupancy)
    REQUIRE(differing_voxels(grid, voxelize_occupancy_gpu(ctx, grid, mesh), voxelize_occupancy(grid, mesh)) == 0);
  test::check_validation_clean(ctx);
  return gpu;
}

// Random triangles with lattice vertices in [lo, hi) per axis, multiples of `step` (32 puts vertices on
// voxel centres and corners, so edges run through column centres and faces lie in voxel faces: the
// ties that the symbolic perturbation and "touching counts" decide), as positions p/64 on a unit grid.
TriMesh random_soup(std::mt19937& rng, int triangles, int64_t lo, int64_t hi, int64_t step = 1) {
  TriMesh m;
  std::uniform_int_distribution<int64_t> coord(lo / step, (hi - 1) / step);
  auto point = [&] {
    return glm::vec3(glm::dvec3(coord(rng), coord(rng), coord(rng)) * double(step) / double(kLatticeUnits));
  };
  for (int t = 0; t < triangles; ++t) {
    const unsigned base = unsigned(m.positions.size());
    glm::vec3 a = point(), b = point(), c = point();
    switch (rng() % 8) {
      case 0: b = a; break;                                        // a segment (zero area)
      case 1: b = a, c = a; break;                                 // a point
      case 2: c = a + (b - a) * 2.0f; break;                       // collinear
      case 3: a.x = std::round(a.x), b.x = a.x, c.x = a.x; break;  // in a voxel face plane
      default: break;
    }
    m.positions.insert(m.positions.end(), {a, b, c});
    m.triangles.push_back({base, base + 1, base + 2});
    if (rng() % 6 == 0) m.triangles.push_back({base, base + 1, base + 2});  // duplicated
    if (rng() % 6 == 0) m.triangles.push_back({base, base + 2, base + 1});  // flipped twin
  }
  return m;
}

// One TriMesh per skin of a glTF file: its skinned primitives' positions and triangles merged.
std::vector<TriMesh> skins_of(const std::string& path) {
  const GltfDocument doc = load_gltf(path);
  std::map<int, TriMesh> by_skin;
  for (const SkinnedPrimitive& p : doc.primitives) by_skin[p.skin].append(TriMesh{p.positions, p.triangles});
  std::vector<TriMesh> out;
  for (auto& [skin, mesh] : by_skin)
    if (!mesh.triangles.empty()) out.push_back(std::move(mesh));
  return out;
}

std::vector<std::string> rigged_models() {
  std::vector<std::string> files;
  for (const auto& f : test::rigged_model_files()) files.push_back(f.string());
  return files;
}

}  // namespace

TEST_CASE("gpu voxelize: random triangle soups give the CPU's grid bit for bit", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  std::mt19937 rng(20261213);
  for (int round = 0; round < 16; ++round) {
    const glm::ivec3 n(4 + int(rng() % 14), 4 + int(rng() % 14), 4 + int(rng() % 14));
    const int64_t span = int64_t(std::max({n.x, n.y, n.z})) * kLatticeUnits;
    // mostly inside the grid; some rounds with triangles several times larger than it
    const bool large = round % 3 == 2;
    const TriMesh soup = random_soup(rng, 10 + int(rng() % 60), large ? -2 * span : -kLatticeUnits,
                                     large ? 3 * span : span + kLatticeUnits, round % 2 ? 32 : 1);
    INFO("round " << round << ": grid " << n.x << "x" << n.y << "x" << n.z << ", " << soup.triangles.size()
                  << " triangles");
    require_same(*ctx, unit_grid(n), soup);
  }
}

TEST_CASE("gpu voxelize: an empty mesh gives an exterior grid", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const std::vector<VoxelClass> gpu = require_same(*ctx, unit_grid({5, 6, 7}), TriMesh{});
  CHECK(count_of(gpu, VoxelClass::Exterior) == gpu.size());
}

TEST_CASE("gpu voxelize: solids with edges through column centres and faces on voxel faces", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const GridSpec g = unit_grid({16, 16, 16});
  auto at_centre = [](int x, int y, int z) { return glm::vec3(x + 0.5f, y + 0.5f, z + 0.5f); };
  TriMesh octa;  // vertices on voxel centres: many columns run exactly through its edges and vertices
  const int c = 8, r = 5;
  octa.positions = {at_centre(c + r, c, c), at_centre(c - r, c, c), at_centre(c, c + r, c),
                    at_centre(c, c - r, c), at_centre(c, c, c + r), at_centre(c, c, c - r)};
  for (unsigned sx = 0; sx < 2; ++sx)
    for (unsigned sy = 0; sy < 2; ++sy)
      for (unsigned sz = 0; sz < 2; ++sz) {
        glm::uvec3 t(sx, 2 + sy, 4 + sz);
        if ((sx + sy + sz) % 2 == 1) std::swap(t.y, t.z);
        octa.triangles.push_back(t);
      }
  const auto solid = require_same(*ctx, g, octa);
  CHECK(count_of(solid, VoxelClass::Interior) > 0);
  require_same(*ctx, g, box_mesh(glm::dvec3(3.5), glm::dvec3(11.5)));  // corners on voxel centres
  require_same(*ctx, g, box_mesh(glm::dvec3(3.0), glm::dvec3(12.0)));  // faces on voxel faces
  TriMesh flipped = octa;
  for (auto& t : flipped.triangles) std::swap(t.y, t.z);
  require_same(*ctx, g, flipped);
}

TEST_CASE("gpu voxelize: a sphere, a torus and a rotated cube give the CPU's grid", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  SECTION("sphere") {
    const TriMesh m = uv_sphere(1.0, 40, 20);
    const auto gpu = require_same(*ctx, grid_for(m, 48), m);
    CHECK(count_of(gpu, VoxelClass::Interior) > 0);
  }
  SECTION("torus") {
    const TriMesh m = torus(1.0, 0.35, 48, 24);
    const auto gpu = require_same(*ctx, grid_for(m, 56), m);
    CHECK(count_of(gpu, VoxelClass::Interior) > 0);
  }
  SECTION("rotated cube") {
    TriMesh m = box_mesh({-1, -1, -1}, {1, 1, 1});
    const glm::dmat3 r = glm::dmat3(glm::cos(0.4), glm::sin(0.4), 0, -glm::sin(0.4), glm::cos(0.4), 0, 0, 0, 1) *
                         glm::dmat3(1, 0, 0, 0, glm::cos(0.7), glm::sin(0.7), 0, -glm::sin(0.7), glm::cos(0.7));
    for (auto& p : m.positions) p = glm::vec3(r * glm::dvec3(p));
    const auto gpu = require_same(*ctx, grid_for(m, 40), m);
    CHECK(count_of(gpu, VoxelClass::Interior) > 0);
  }
}

TEST_CASE("gpu voxelize: every bundled rigged model gives the CPU's grid", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const std::vector<std::string> files = rigged_models();
  REQUIRE(files.size() >= 5);
  int resolution = 64;
  for (const std::string& file : files) {
    const std::vector<TriMesh> skins = skins_of(file);
    CHECK(!skins.empty());
    for (const TriMesh& skin : skins) {
      INFO(file << " at resolution " << resolution << ", " << skin.triangles.size() << " triangles");
      const auto gpu = require_same(*ctx, grid_for(skin, resolution), skin, false);
      CHECK(count_of(gpu, VoxelClass::Boundary) > 0);
    }
    resolution = resolution >= 96 ? 64 : resolution + 16;
  }
}

TEST_CASE("gpu voxelize: many thin slabs and work-list batches give the same grid", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const TriMesh m = torus(1.0, 0.45, 32, 16);
  const GridSpec grid = grid_for(m, 32);
  const std::vector<VoxelClass> cpu = voxelize_skin(grid, m);
  const WindowOccupancy cpu_occupancy = voxelize_occupancy_window(grid, m);
  const uint64_t layer = uint64_t(grid.dims.x) * grid.dims.y;
  for (const detail::GpuVoxelizeTuning tuning : {detail::GpuVoxelizeTuning{1, 0}, detail::GpuVoxelizeTuning{0, 700},
                                                 detail::GpuVoxelizeTuning{8 * layer, 3000}}) {
    GpuVoxelizeStats stats;
    const VoxelBricks gpu = detail::voxelize_bricks_gpu(*ctx, grid, m, tuning, &stats);
    INFO("slab voxels " << tuning.slab_voxels << ", batch items " << tuning.batch_items << ": " << stats.summary());
    CHECK((tuning.slab_voxels == 0 || stats.slabs >= uint32_t(grid.dims.z / 8)));
    CHECK((tuning.batch_items == 0 || stats.dispatches > 8 * stats.slabs));
    REQUIRE(differing_voxels(grid, gpu.dense(), cpu) == 0);
    const WindowOccupancy occ = detail::voxelize_occupancy_window_gpu(*ctx, grid, m, tuning);
    REQUIRE(occ.dims == cpu_occupancy.dims);
    REQUIRE(occ.values == cpu_occupancy.values);
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu voxelize: one triangle spanning a 200-column grid stays exact (no loop cut)", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  // 200 x 200 columns along every axis, 40 000 voxels in the triangle's bounding box per column
  // layer; its corners stick out of the grid. A closed tetrahedron as large gives interior work too.
  const glm::ivec3 n(200, 200, 200);
  const float s = 200.0f;
  TriMesh tri;
  tri.positions = {{-3.0f, -2.0f, 1.5f}, {s + 5.0f, 7.25f, s * 0.6f}, {11.0f, s + 3.0f, s + 2.0f}};
  tri.triangles = {{0, 1, 2}};
  const auto gpu = require_same(*ctx, unit_grid(n), tri, false);
  CHECK(count_of(gpu, VoxelClass::Boundary) > 200 * 200);

  TriMesh tet;
  tet.positions = {{-5.0f, -5.0f, -5.0f}, {s + 50.0f, 10.0f, 3.0f}, {7.0f, s + 50.0f, 9.0f}, {4.0f, 6.0f, s + 50.0f}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const auto solid = require_same(*ctx, unit_grid(n), tet, false);
  CHECK(count_of(solid, VoxelClass::Interior) > 200 * 200 * 20);
}

// Timings for the report (not run by default): aiw_tests "[.bench]".
TEST_CASE("gpu voxelize: CesiumMan timings at resolution 256 and 384", "[.bench]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const TriMesh skin = skins_of(test::data_path("rigged/khronos-CesiumMan/CesiumMan.glb").string()).at(0);
  for (int resolution : {256, 384}) {
    const GridSpec grid = grid_for(skin, resolution);
    auto ms = [](auto t0) {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    std::vector<double> cpu_ms, gpu_ms, dev_ms;
    std::vector<VoxelClass> cpu, gpu;
    for (int run = 0; run < 4; ++run) {
      auto t0 = std::chrono::steady_clock::now();
      cpu = voxelize_skin(grid, skin);
      if (run) cpu_ms.push_back(ms(t0));
      GpuVoxelizeStats st;
      gpu = voxelize_skin_gpu(*ctx, grid, skin, &st);
      if (run) gpu_ms.push_back(st.wall_ms), dev_ms.push_back(st.device_ms);
      if (run == 3) std::cout << "  " << st.summary() << "\n";
    }
    REQUIRE(differing_voxels(grid, gpu, cpu) == 0);
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::cout << "CesiumMan resolution " << resolution << " (" << grid.dims.x << "x" << grid.dims.y << "x"
              << grid.dims.z << "): CPU " << median(cpu_ms) << " ms, GPU wall " << median(gpu_ms) << " ms, device "
              << median(dev_ms) << " ms\n";
  }
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu voxelize: occupancies on windows that stick out of, miss or fill the grid", "[gpu][voxelize]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const GridSpec g = unit_grid({18, 22, 15});
  const TriMesh meshes[] = {
      box_mesh(glm::dvec3(4, 5, 6), glm::dvec3(7, 8, 9)),          // faces on voxel planes
      box_mesh(glm::dvec3(-5, 1.2, 1.7), glm::dvec3(25, 3.5, 4)),  // clipped at both ends of x
      box_mesh(glm::dvec3(-3), glm::dvec3(40)),                    // encloses the whole grid
      box_mesh(glm::dvec3(30), glm::dvec3(31)),                    // misses the grid
  };
  std::vector<std::vector<uint8_t>> gpu_all;
  for (const TriMesh& m : meshes) {
    const auto& gpu = gpu_all.emplace_back(voxelize_occupancy_gpu(*ctx, g, m));
    REQUIRE(differing_voxels(g, gpu, voxelize_occupancy(g, m)) == 0);
    const WindowOccupancy wg = voxelize_occupancy_window_gpu(*ctx, g, m), wc = voxelize_occupancy_window(g, m);
    CHECK(wg.first == wc.first);
    CHECK(wg.dims == wc.dims);
    CHECK(wg.values == wc.values);
  }
  const auto& all = gpu_all[2];
  CHECK(std::count(all.begin(), all.end(), uint8_t(1)) == g.count());
  test::check_validation_clean(*ctx);
}
