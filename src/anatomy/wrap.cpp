#include "anatomy/wrap.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include "anatomy/decimate.hpp"
#include "anatomy/isosurface.hpp"
#include "anatomy/mesh_measure.hpp"
#include "anatomy/mesh_smooth.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/voxelize.hpp"

namespace aiw {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

SolidGrid solid_of_meshes(const std::vector<TriMesh>& meshes, double voxel, double pad, int threads) {
  if (!(voxel > 0) || !std::isfinite(voxel)) fail(ErrorKind::Input, "wrap: the voxel width must be a positive number");
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  size_t triangles = 0;
  for (const auto& m : meshes) {
    if (m.triangles.empty()) continue;
    lo = glm::min(lo, m.bbox_min()), hi = glm::max(hi, m.bbox_max());
    triangles += m.triangles.size();
  }
  if (triangles == 0)
    fail(ErrorKind::Input, "wrap: the input meshes have no triangles; give at least one non-empty mesh");
  SolidGrid s;
  s.grid.width = voxel;
  s.grid.origin = lo - glm::dvec3(pad);
  const glm::dvec3 span = hi - lo + glm::dvec3(2 * pad);
  const glm::dvec3 dims = glm::ceil(span / voxel) + 1.0;
  if (dims.x > kMaxGridDim || dims.y > kMaxGridDim || dims.z > kMaxGridDim || dims.x * dims.y * dims.z > 2147483647.0)
    fail(ErrorKind::Input, "wrap: a grid of " + fmt(dims.x, 6) + " x " + fmt(dims.y, 6) + " x " + fmt(dims.z, 6) +
                               " voxels is too large; lower the resolution");
  s.grid.dims = glm::ivec3(dims);
  s.block.dims = s.grid.dims;
  s.solid.assign(s.block.count(), 0);
  // Each mesh on a sub-block of the same lattice (a whole number of voxels from the grid's origin), so
  // the cost of a mesh follows its own size, not the whole grid's.
  std::vector<size_t> order;
  for (size_t i = 0; i < meshes.size(); ++i)
    if (!meshes[i].triangles.empty()) order.push_back(i);
  std::mutex merge;
  parallel_for(order.size(), threads, [&](size_t k) {
    const TriMesh& m = meshes[order[k]];
    const glm::ivec3 first =
        glm::max(glm::ivec3(glm::floor((m.bbox_min() - s.grid.origin) / voxel)) - 2, glm::ivec3(0));
    const glm::ivec3 last =
        glm::min(glm::ivec3(glm::floor((m.bbox_max() - s.grid.origin) / voxel)) + 2, s.grid.dims - 1);
    GridSpec sub;
    sub.width = voxel;
    sub.origin = s.grid.origin + glm::dvec3(first) * voxel;
    sub.dims = last - first + 1;
    const std::vector<uint8_t> occ = voxelize_occupancy(sub, m);
    std::lock_guard<std::mutex> lock(merge);
    for (int z = 0; z < sub.dims.z; ++z)
      for (int y = 0; y < sub.dims.y; ++y)
        for (int x = 0; x < sub.dims.x; ++x)
          if (occ[size_t(sub.index(x, y, z))]) s.solid[s.block.index(first.x + x, first.y + y, first.z + z)] = 1;
  });
  return s;
}

TriMesh surface_of_solid(const SolidGrid& s, double offset, double smoothing, double step, int taubin_iterations,
                         int threads) {
  const double h = s.grid.width;
  if (!(step >= h / 4)) fail(ErrorKind::Input, "wrap: the sampling step must be at least a quarter voxel");
  std::vector<float> field = signed_distance(s.block, s.solid, threads);
  for (auto& v : field) v = float(v * h - offset);
  gaussian_blur(s.block, field, smoothing / h, threads);
  // Samples every `step` over the block (voxel centres span origin + h/2 .. origin + (dims - 1/2) h).
  const glm::dvec3 first = s.grid.origin + glm::dvec3(0.5 * h);
  const glm::dvec3 span = glm::dvec3(s.grid.dims - 1) * h;
  VoxelBlock coarse;
  coarse.dims = glm::ivec3(glm::floor(span / step)) + 1;
  std::vector<float> samples(coarse.count());
  parallel_for(size_t(coarse.dims.z), threads, [&](size_t z) {
    for (int y = 0; y < coarse.dims.y; ++y)
      for (int x = 0; x < coarse.dims.x; ++x) {
        const glm::dvec3 p = glm::dvec3(x, y, double(z)) * step / h;  // in fine voxel coordinates
        samples[coarse.index(x, y, int(z))] = sample_trilinear(s.block, field, p);
      }
  });
  // Pockets: outside samples that the border cannot reach through outside samples would give inner,
  // inward-facing surfaces (a void deeper than the offset behind a channel that the offset closes).
  // Connectivity is that of the tetrahedra's edges, the 14 neighbours (+-) of the Freudenthal split.
  {
    std::vector<uint8_t> reached(samples.size(), 0);
    std::vector<size_t> stack;
    const glm::ivec3 d = coarse.dims;
    for (int z = 0; z < d.z; ++z)
      for (int y = 0; y < d.y; ++y)
        for (int x = 0; x < d.x; ++x)
          if (x == 0 || y == 0 || z == 0 || x == d.x - 1 || y == d.y - 1 || z == d.z - 1) {
            const size_t i = coarse.index(x, y, z);
            reached[i] = 1, stack.push_back(i);
          }
    static const int kSteps[7][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      const int x = int(i % size_t(d.x)), y = int(i / size_t(d.x) % size_t(d.y)),
                z = int(i / (size_t(d.x) * size_t(d.y)));
      for (const auto& st : kSteps)
        for (int sign : {1, -1}) {
          const int nx = x + sign * st[0], ny = y + sign * st[1], nz = z + sign * st[2];
          if (nx < 0 || ny < 0 || nz < 0 || nx >= d.x || ny >= d.y || nz >= d.z) continue;
          const size_t j = coarse.index(nx, ny, nz);
          if (!reached[j] && samples[j] >= 0.0f) reached[j] = 1, stack.push_back(j);
        }
    }
    for (size_t i = 0; i < samples.size(); ++i)
      if (!reached[i] && samples[i] >= 0.0f) samples[i] = -1e-6f * float(step);
  }
  TriMesh mesh = marching_tetrahedra(coarse, samples, first, step, 0.0f);
  if (taubin_iterations > 0) taubin_smooth(mesh, taubin_iterations);
  return mesh;
}

namespace {

// Fails with an input error naming the option when a wrap option is out of its range.
void check_wrap_options(const WrapOptions& opt) {
  if (!(opt.offset >= 0) || !(opt.close_radius >= 0) || !(opt.smoothing >= 0))
    fail(ErrorKind::Input, "wrap: offset, closing radius and smoothing must be numbers >= 0");
  if (opt.resolution < 16 || opt.resolution > kMaxResolution)
    fail(ErrorKind::Input, "wrap: resolution " + std::to_string(opt.resolution) + " is outside [16, " +
                               std::to_string(kMaxResolution) + "]");
}

// The report's "output" object: size, topology, volume and area of the wrapped skin.
nlohmann::json output_report(const TriMesh& mesh, const EdgeTopology& topo) {
  return {{"vertices", mesh.positions.size()},
          {"triangles", mesh.triangles.size()},
          {"components", topo.components},
          {"closed_manifold", topo.closed_manifold()},
          {"degenerate_triangles", topo.degenerate_triangles},
          {"volume", signed_volume(mesh)},
          {"area", surface_area(mesh)}};
}

}  // namespace

WrapResult wrap_meshes(const std::vector<TriMesh>& meshes, const WrapOptions& opt,
                       const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  check_wrap_options(opt);
  WrapResult result;
  nlohmann::json& rep = result.report;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  size_t input_triangles = 0;
  for (const auto& m : meshes)
    if (!m.triangles.empty())
      lo = glm::min(lo, m.bbox_min()), hi = glm::max(hi, m.bbox_max()), input_triangles += m.triangles.size();
  if (input_triangles == 0) fail(ErrorKind::Input, "wrap: the input meshes have no triangles");
  const glm::dvec3 ext = hi - lo;
  const double longest = std::max({ext.x, ext.y, ext.z});
  const double h = longest / opt.resolution;
  const double sigma = opt.smoothing > 0 ? opt.smoothing : std::max(h, opt.offset / 2);
  const double pad = opt.offset + opt.close_radius + 3 * sigma + 10 * h;

  auto t = Clock::now();
  SolidGrid s = solid_of_meshes(meshes, h, pad, opt.threads);
  size_t occupied = 0;
  for (uint8_t v : s.solid) occupied += v;
  rep["input"] = {{"meshes", meshes.size()},
                  {"triangles", input_triangles},
                  {"bbox_min", {lo.x, lo.y, lo.z}},
                  {"bbox_max", {hi.x, hi.y, hi.z}}};
  rep["grid"] = {
      {"dims", {s.grid.dims.x, s.grid.dims.y, s.grid.dims.z}}, {"voxel_width", h}, {"resolution", opt.resolution}};
  rep["voxels_occupied"] = occupied;
  say("voxelized " + std::to_string(meshes.size()) + " meshes on " + std::to_string(s.grid.dims.x) + "x" +
      std::to_string(s.grid.dims.y) + "x" + std::to_string(s.grid.dims.z) + " voxels of " + fmt(h) + " (" +
      fmt(seconds_since(t), 2) + " s)");

  t = Clock::now();
  s.solid = close_mask(s.block, s.solid, opt.close_radius / h, opt.threads);
  size_t closed = 0;
  for (uint8_t v : s.solid) closed += v;
  const size_t filled = opt.fill_cavities ? fill_cavities(s.block, s.solid) : 0;
  rep["voxels_added_by_closing"] = closed - occupied;
  rep["voxels_added_by_cavity_fill"] = filled;
  say("closed gaps (radius " + fmt(opt.close_radius) + "): +" + std::to_string(closed - occupied) +
      " voxels; filled cavities: +" + std::to_string(filled) + " (" + fmt(seconds_since(t), 2) + " s)");

  t = Clock::now();
  // Extract densely (every 2 fine voxels), smooth, then decimate to the target: the quadric decimator
  // keeps detail where the surface bends and keeps it a closed manifold.
  const double step = 2 * h;
  TriMesh mesh = surface_of_solid(s, opt.offset, sigma, step, opt.taubin_iterations, opt.threads);
  const size_t dense = mesh.triangles.size();
  say("surface at offset " + fmt(opt.offset) + ", sampled every " + fmt(step) + ": " + std::to_string(dense) +
      " triangles (" + fmt(seconds_since(t), 2) + " s)");
  if (opt.target_triangles > 0 && dense > size_t(opt.target_triangles)) {
    t = Clock::now();
    mesh = decimate_quadric(mesh, size_t(opt.target_triangles));
    say("decimated to " + std::to_string(mesh.triangles.size()) + " triangles (" + fmt(seconds_since(t), 2) + " s)");
  }
  rep["dense_triangles"] = dense;
  const EdgeTopology topo = edge_topology(mesh);
  say("skin: " + std::to_string(mesh.triangles.size()) + " triangles, " + std::to_string(topo.components) +
      " component(s)" + (topo.closed_manifold() ? ", closed manifold" : ", NOT a closed manifold"));
  if (!topo.closed_manifold())
    fail(ErrorKind::Internal, "wrap: the extracted surface is not a closed manifold (" +
                                  std::to_string(topo.boundary_edges) + " boundary, " +
                                  std::to_string(topo.nonmanifold_edges) + " non-manifold, " +
                                  std::to_string(topo.misoriented_edges) + " misoriented edges)");
  rep["smoothing_sigma"] = sigma;
  rep["offset"] = opt.offset;
  rep["close_radius"] = opt.close_radius;
  rep["sampling_step"] = step;
  rep["taubin_iterations"] = opt.taubin_iterations;
  rep["output"] = output_report(mesh, topo);
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace aiw
