// Tests of the CPU voxelizer (src/cpu/voxelize.hpp): solid fill of analytic meshes against their
// exact polyhedral volume, robustness of the interior rule (holes, inverted, duplicated, overlapping
// parts), independence from triangle order, and mark_boundary against a brute-force sampler.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

#include "core/error.hpp"
#include "cpu/voxelize.hpp"
#include "test_meshes.hpp"

using namespace aiw;

namespace {

using aiw::test::box_mesh;
using aiw::test::grid_for;
using aiw::test::kPi;
using aiw::test::torus;
using aiw::test::unit_grid;
using aiw::test::uv_sphere;

TriMesh flipped(TriMesh m) {
  for (auto& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

// Same surface, triangles in a shuffled order and each one's vertices rotated cyclically.
TriMesh shuffled(TriMesh m, unsigned seed) {
  std::mt19937 rng(seed);
  std::shuffle(m.triangles.begin(), m.triangles.end(), rng);
  for (auto& t : m.triangles)
    for (unsigned r = rng() % 3; r > 0; --r) t = {t.y, t.z, t.x};
  return m;
}

// ---- measures of the snapped mesh, in voxel units ----

glm::dvec3 in_voxels(const glm::i64vec3& p) { return glm::dvec3(p) / double(kLatticeUnits); }

double volume_in_voxels(const std::vector<LatticeTriangle>& tris) {
  double v = 0;
  for (const auto& t : tris) v += glm::dot(in_voxels(t.v[0]), glm::cross(in_voxels(t.v[1]), in_voxels(t.v[2])));
  return std::abs(v) / 6.0;
}

double area_in_voxels(const std::vector<LatticeTriangle>& tris) {
  double a = 0;
  for (const auto& t : tris) a += glm::length(glm::cross(in_voxels(t.v[1] - t.v[0]), in_voxels(t.v[2] - t.v[0]))) / 2.0;
  return a;
}

struct Counts {
  int64_t exterior = 0, interior = 0, boundary = 0;
};

Counts count(const std::vector<VoxelClass>& classes) {
  Counts c;
  for (VoxelClass v : classes) {
    if (v == VoxelClass::Exterior) ++c.exterior;
    if (v == VoxelClass::Interior) ++c.interior;
    if (v == VoxelClass::Boundary) ++c.boundary;
  }
  return c;
}

// The voxel counts bound the exact volume V: interior <= V <= interior + boundary, and
// interior + boundary/2 is within one voxel layer (the surface area) of V.
void check_volume_bounds(const Counts& c, double volume, double area) {
  INFO("interior " << c.interior << " boundary " << c.boundary << " volume " << volume << " area " << area);
  CHECK(double(c.interior) <= volume);
  CHECK(volume <= double(c.interior + c.boundary));
  CHECK(std::abs(double(c.interior) + 0.5 * double(c.boundary) - volume) <= area);
}

void check_solid(const TriMesh& mesh, int resolution) {
  const GridSpec g = grid_for(mesh, resolution);
  const auto tris = snap_triangles(g, mesh);
  check_volume_bounds(count(voxelize_skin(g, mesh)), volume_in_voxels(tris), area_in_voxels(tris));
}

VoxelClass class_at(const GridSpec& g, const std::vector<VoxelClass>& classes, const glm::dvec3& p) {
  const glm::ivec3 c = g.voxel_of(p);
  REQUIRE(g.contains(c));
  return classes[size_t(g.index(c.x, c.y, c.z))];
}

// ---- brute force for mark_boundary ----

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5), in doubles.
double distance_to_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  auto segment = [&](const glm::dvec3& s, const glm::dvec3& e) {
    const glm::dvec3 d = e - s;
    const double len2 = glm::dot(d, d);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - s, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (s + t * d));
  };
  const glm::dvec3 n = glm::cross(ab, ac);
  const double n2 = glm::dot(n, n);
  if (n2 > 0) {
    const double dist = glm::dot(ap, n) / n2;
    const glm::dvec3 q = p - dist * n;  // projection onto the plane
    const double u = glm::dot(glm::cross(b - q, c - q), n), v = glm::dot(glm::cross(c - q, a - q), n),
                 w = glm::dot(glm::cross(a - q, b - q), n);
    if (u >= 0 && v >= 0 && w >= 0) return glm::length(p - q);
  }
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

// Samples the triangle on a barycentric grid with spacing <= 2 lattice units. `must` gets every
// voxel whose closed box surely holds a sample; `near` every voxel whose box lies within (L∞)
// the spacing of a sample: a voxel the triangle touches is always near.
void sample_triangle(const GridSpec& g, const LatticeTriangle& t, std::set<int64_t>& must, std::set<int64_t>& near) {
  const glm::dvec3 a(t.v[0]), b(t.v[1]), c(t.v[2]);
  const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  const int n = std::max(1, int(std::ceil(longest / 2.0)));
  const double spacing = longest / n + 1e-6;
  const double w = double(kLatticeUnits);
  auto add_box = [&](std::set<int64_t>& set, const glm::dvec3& lo, const glm::dvec3& hi) {
    const glm::ivec3 i0 = glm::max(glm::ivec3(glm::floor(lo / w)), glm::ivec3(0));
    const glm::ivec3 i1 = glm::min(glm::ivec3(glm::floor(hi / w)), g.dims - 1);
    for (int z = i0.z; z <= i1.z; ++z)
      for (int y = i0.y; y <= i1.y; ++y)
        for (int x = i0.x; x <= i1.x; ++x) set.insert(g.index(x, y, z));
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const glm::dvec3 p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
      add_box(near, p - spacing, p + spacing);
      // Samples at exact lattice vertices: every closed box holding them; else only a box holding them
      // by a margin (a rounded sample on a face proves nothing about its neighbour).
      const bool exact = (i == 0 && j == 0) || (i == n && j == 0) || (i == 0 && j == n);
      if (exact) {
        const glm::dvec3 lo = p - w, hi = p;  // boxes [64k, 64k+64] with 64k in [p-64, p]
        add_box(must, glm::ceil(lo / w) * w, hi);
      } else {
        const glm::dvec3 cell = glm::floor(p / w);
        const glm::dvec3 f = p - cell * w;
        if (glm::all(glm::greaterThan(f, glm::dvec3(1e-6))) && glm::all(glm::lessThan(f, glm::dvec3(w - 1e-6))))
          add_box(must, p, p);
      }
    }
}

glm::i64vec3 random_lattice_point(std::mt19937& rng, int64_t lo, int64_t hi) {
  std::uniform_int_distribution<int64_t> d(lo, hi);
  return {d(rng), d(rng), d(rng)};
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TEST_CASE("voxelize: a closed lattice-aligned cube is solid, with exactly one boundary layer each side", "[voxelize]") {
  const TriMesh cube = box_mesh(glm::dvec3(-1), glm::dvec3(1));
  const GridSpec g = grid_for(cube, 48);
  REQUIRE(g.dims == glm::ivec3(52));
  const auto tris = snap_triangles(g, cube);
  for (const auto& t : tris)
    for (const auto& v : t.v)
      for (int i = 0; i < 3; ++i) REQUIRE((v[i] == 2 * kLatticeUnits || v[i] == 50 * kLatticeUnits));
  const Counts c = count(voxelize_skin(g, cube));
  // faces lie on voxel faces: voxels 1..50 touch the closed cube, voxels 3..48 are inside it
  CHECK(c.interior == 46 * 46 * 46);
  CHECK(c.boundary == 50 * 50 * 50 - 46 * 46 * 46);
  check_volume_bounds(c, volume_in_voxels(tris), area_in_voxels(tris));
}

TEST_CASE("voxelize: a grid too big for one winding band gives the exact cube", "[voxelize]") {
  // 180³ voxels exceed one band of interior_votes, so every axis is swept in several bands
  const TriMesh cube = box_mesh(glm::dvec3(-1), glm::dvec3(1));
  const GridSpec g = grid_for(cube, 176);
  REQUIRE(g.dims == glm::ivec3(180));
  const Counts c = count(voxelize_skin(g, cube));
  CHECK(c.interior == int64_t(174) * 174 * 174);
  CHECK(c.boundary == int64_t(178) * 178 * 178 - int64_t(174) * 174 * 174);
}

TEST_CASE("voxelize: a closed rotated cube is solid", "[voxelize]") {
  TriMesh cube = box_mesh(glm::dvec3(-1), glm::dvec3(1));
  const double a = 0.5, b = 0.3;
  for (auto& p : cube.positions) {
    glm::dvec3 q(p);
    q = {q.x * std::cos(a) - q.y * std::sin(a), q.x * std::sin(a) + q.y * std::cos(a), q.z};
    q = {q.x, q.y * std::cos(b) - q.z * std::sin(b), q.y * std::sin(b) + q.z * std::cos(b)};
    p = glm::vec3(q);
  }
  check_solid(cube, 56);
}

TEST_CASE("voxelize: a closed UV sphere is solid", "[voxelize]") {
  const TriMesh sphere = uv_sphere(1.0, 48, 24);
  check_solid(sphere, 64);
  const GridSpec g = grid_for(sphere, 64);
  const auto classes = voxelize_skin(g, sphere);
  CHECK(class_at(g, classes, glm::dvec3(0.01, 0.02, 0.03)) == VoxelClass::Interior);
  CHECK(class_at(g, classes, glm::dvec3(0.99, 0.99, 0.99)) == VoxelClass::Exterior);
}

TEST_CASE("voxelize: a torus is solid and its hole stays exterior", "[voxelize]") {
  const TriMesh ring = torus(1.0, 0.35, 64, 32);
  check_solid(ring, 56);
  const GridSpec g = grid_for(ring, 56);
  const auto classes = voxelize_skin(g, ring);
  CHECK(class_at(g, classes, glm::dvec3(0.0, 0.0, 0.0)) == VoxelClass::Exterior);
  CHECK(class_at(g, classes, glm::dvec3(0.3, -0.2, 0.0)) == VoxelClass::Exterior);
  CHECK(class_at(g, classes, glm::dvec3(1.0, 0.0, 0.0)) == VoxelClass::Interior);
  CHECK(class_at(g, classes, glm::dvec3(0.0, -1.0, 0.05)) == VoxelClass::Interior);
}

TEST_CASE("voxelize: the solid matches the generalized winding number of a closed mesh", "[voxelize]") {
  // Independent reference: the solid-angle winding number (Jacobson et al. 2013) at voxel centres.
  const TriMesh meshes[] = {uv_sphere(1.0, 16, 8), torus(1.0, 0.4, 16, 8)};
  for (const TriMesh& mesh : meshes) {
    const GridSpec g = grid_for(mesh, 24);
    const auto classes = voxelize_skin(g, mesh);
    const auto tris = snap_triangles(g, mesh);
    const AxisWinding windings[] = {axis_winding(g, tris, 0), axis_winding(g, tris, 1), axis_winding(g, tris, 2)};
    for (int64_t i = 0; i < g.count(); ++i) {
      if (classes[size_t(i)] == VoxelClass::Boundary) continue;
      const glm::dvec3 p = glm::dvec3(g.coord(i)) + 0.5;  // voxel units, like in_voxels
      double omega = 0;
      for (const auto& t : tris) {
        const glm::dvec3 a = in_voxels(t.v[0]) - p, b = in_voxels(t.v[1]) - p, c = in_voxels(t.v[2]) - p;
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        omega += 2 * std::atan2(glm::dot(a, glm::cross(b, c)),
                                la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb);
      }
      const bool inside = std::abs(omega / (4 * kPi)) > 0.5;
      INFO("voxel " << i);
      REQUIRE((classes[size_t(i)] == VoxelClass::Interior) == inside);
      for (const AxisWinding& w : windings) {
        REQUIRE(w.from_below[size_t(i)] == (inside ? 1 : 0));
        REQUIRE(w.from_above[size_t(i)] == (inside ? 1 : 0));
      }
    }
  }
}

TEST_CASE("voxelize: a sphere with a small open hole is still solid", "[voxelize]") {
  const TriMesh closed = uv_sphere(1.0, 48, 24);
  TriMesh open = closed;
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 48);  // the north cap fan
  const GridSpec g = grid_for(closed, 64);
  const Counts c_closed = count(voxelize_skin(g, closed)), c_open = count(voxelize_skin(g, open));
  INFO("closed interior " << c_closed.interior << ", open interior " << c_open.interior);
  CHECK(std::abs(double(c_open.interior - c_closed.interior)) <= 0.02 * double(c_closed.interior));
  CHECK(std::abs(double(c_open.interior + c_open.boundary - c_closed.interior - c_closed.boundary)) <=
        0.02 * double(c_closed.interior + c_closed.boundary));
}

TEST_CASE("voxelize: a sphere with a few flipped triangles is still solid", "[voxelize]") {
  const TriMesh closed = uv_sphere(1.0, 48, 24);
  TriMesh damaged = closed;
  for (size_t t = 100; t < damaged.triangles.size(); t += 97) std::swap(damaged.triangles[t].y, damaged.triangles[t].z);
  const GridSpec g = grid_for(closed, 48);
  const Counts a = count(voxelize_skin(g, closed)), b = count(voxelize_skin(g, damaged));
  CHECK(a.boundary == b.boundary);
  CHECK(std::abs(double(a.interior - b.interior)) <= 0.01 * double(a.interior));
}

TEST_CASE("voxelize: an inverted mesh gives the same grid", "[voxelize]") {
  const TriMesh meshes[] = {uv_sphere(1.0, 48, 24), torus(1.0, 0.35, 64, 32)};
  for (const TriMesh& mesh : meshes) {
    const GridSpec g = grid_for(mesh, 48);
    CHECK(voxelize_skin(g, flipped(mesh)) == voxelize_skin(g, mesh));
  }
}

TEST_CASE("voxelize: duplicated triangles give the same grid", "[voxelize]") {
  const TriMesh sphere = uv_sphere(1.0, 48, 24);
  TriMesh twice = sphere;
  twice.append(sphere);
  const GridSpec g = grid_for(sphere, 48);
  CHECK(voxelize_skin(g, twice) == voxelize_skin(g, sphere));
}

TEST_CASE("voxelize: two overlapping closed cubes give a solid union", "[voxelize]") {
  TriMesh two = box_mesh(glm::dvec3(-1.0, -1.0, -1.0), glm::dvec3(0.35, 0.37, 0.33));
  two.append(box_mesh(glm::dvec3(-0.41, -0.38, -0.43), glm::dvec3(1.0, 1.0, 1.0)));
  const GridSpec g = grid_for(two, 48);
  const auto tris = snap_triangles(g, two);
  // the union of the two snapped boxes, in voxel units
  glm::dvec3 lo[2], hi[2];
  for (int k = 0; k < 2; ++k) {
    lo[k] = glm::dvec3(1e9);
    hi[k] = glm::dvec3(-1e9);
    for (size_t t = 12 * size_t(k); t < 12 * size_t(k) + 12; ++t)
      for (const auto& v : tris[t].v) {
        lo[k] = glm::min(lo[k], in_voxels(v));
        hi[k] = glm::max(hi[k], in_voxels(v));
      }
  }
  auto vol = [](glm::dvec3 a, glm::dvec3 b) {
    const glm::dvec3 e = glm::max(b - a, glm::dvec3(0));
    return e.x * e.y * e.z;
  };
  auto area = [](glm::dvec3 a, glm::dvec3 b) {
    const glm::dvec3 e = b - a;
    return 2 * (e.x * e.y + e.y * e.z + e.z * e.x);
  };
  const double union_volume =
      vol(lo[0], hi[0]) + vol(lo[1], hi[1]) - vol(glm::max(lo[0], lo[1]), glm::min(hi[0], hi[1]));
  const auto classes = voxelize_skin(g, two);
  check_volume_bounds(count(classes), union_volume, area(lo[0], hi[0]) + area(lo[1], hi[1]));
  for (int64_t i = 0; i < g.count(); ++i) {
    const glm::dvec3 c = glm::dvec3(g.coord(i)) + 0.5;
    bool strictly_inside = false;
    for (int k = 0; k < 2; ++k)
      strictly_inside |= glm::all(glm::greaterThan(c, lo[k] + 0.5)) && glm::all(glm::lessThan(c, hi[k] - 0.5));
    // (faces of one cube inside the other are skin too: those voxels are Boundary)
    if (strictly_inside) REQUIRE(classes[size_t(i)] != VoxelClass::Exterior);
  }
}

TEST_CASE("voxelize: shuffling the triangle order gives the bit-identical grid", "[voxelize]") {
  std::mt19937 rng(7);
  TriMesh soup;  // a random non-manifold soup on top of closed meshes
  std::uniform_real_distribution<float> d(-1.2f, 1.2f);
  for (unsigned t = 0; t < 60; ++t) {
    for (int k = 0; k < 3; ++k) soup.positions.push_back({d(rng), d(rng), d(rng)});
    soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  const TriMesh meshes[] = {uv_sphere(1.0, 48, 24), torus(1.0, 0.35, 64, 32), soup};
  for (const TriMesh& mesh : meshes) {
    const GridSpec g = grid_for(mesh, 48);
    const auto tris = snap_triangles(g, mesh), tris_a = snap_triangles(g, shuffled(mesh, 1)),
               tris_b = snap_triangles(g, shuffled(mesh, 2));
    std::vector<uint8_t> fa, fb, f;
    mark_boundary(g, tris_a, fa);
    mark_boundary(g, tris_b, fb);
    mark_boundary(g, tris, f);
    CHECK(fa == fb);
    CHECK(fa == f);
    CHECK(interior_votes(g, tris_a) == interior_votes(g, tris_b));
    CHECK(interior_votes(g, tris_a) == interior_votes(g, tris));
    CHECK(voxelize_skin(g, shuffled(mesh, 3)) == voxelize_skin(g, shuffled(mesh, 4)));
  }
}

TEST_CASE("voxelize: a single triangle marks its vertices' voxels and stays near its plane", "[voxelize]") {
  std::mt19937 rng(11);
  const GridSpec g = unit_grid(24);
  const int64_t top = 24 * kLatticeUnits;
  for (int trial = 0; trial < 20; ++trial) {
    LatticeTriangle t{{random_lattice_point(rng, 0, top - 1), random_lattice_point(rng, 0, top - 1),
                       random_lattice_point(rng, 0, top - 1)}};
    std::vector<uint8_t> flags;
    mark_boundary(g, {t}, flags);
    for (const auto& v : t.v) {
      const glm::i64vec3 c = v / kLatticeUnits;
      CHECK(flags[size_t(g.index(int(c.x), int(c.y), int(c.z)))] == 1);
    }
    const glm::dvec3 a = in_voxels(t.v[0]),
                     n = glm::normalize(glm::cross(in_voxels(t.v[1]) - a, in_voxels(t.v[2]) - a));
    int64_t marked = 0;
    for (int64_t i = 0; i < g.count(); ++i) {
      if (!flags[size_t(i)]) continue;
      ++marked;
      const glm::dvec3 centre = glm::dvec3(g.coord(i)) + 0.5;
      // a box touching the plane has its centre within half a diagonal of it
      REQUIRE(std::abs(glm::dot(centre - a, n)) <= std::sqrt(3.0) / 2 + 1e-9);
    }
    CHECK(marked >= 1);
  }
}

TEST_CASE("voxelize: touching a voxel counts as overlap, a lattice unit away does not", "[voxelize]") {
  const GridSpec g = unit_grid(8);
  const int64_t W = kLatticeUnits;
  auto marked_z = [&](const LatticeTriangle& t) {
    std::vector<uint8_t> flags;
    mark_boundary(g, {t}, flags);
    std::set<int> zs;
    for (int64_t i = 0; i < g.count(); ++i)
      if (flags[size_t(i)]) zs.insert(g.coord(i).z);
    return zs;
  };
  // a triangle lying in the face z = 2W marks the layers on both sides
  CHECK(marked_z({{{W + 7, W + 5, 2 * W}, {5 * W + 3, W + 9, 2 * W}, {2 * W + 1, 5 * W + 1, 2 * W}}}) ==
        std::set<int>{1, 2});
  CHECK(marked_z({{{W + 7, W + 5, 2 * W + 1}, {5 * W + 3, W + 9, 2 * W + 1}, {2 * W + 1, 5 * W + 1, 2 * W + 1}}}) ==
        std::set<int>{2});
  // a triangle whose only contact is one vertex on a voxel corner marks all 8 voxels of that corner
  {
    const LatticeTriangle t{
        {{3 * W, 3 * W, 3 * W}, {3 * W + 40, 3 * W + 20, 3 * W + 30}, {3 * W + 10, 3 * W + 50, 3 * W + 20}}};
    std::vector<uint8_t> flags;
    mark_boundary(g, {t}, flags);
    for (int z = 2; z <= 3; ++z)
      for (int y = 2; y <= 3; ++y)
        for (int x = 2; x <= 3; ++x) CHECK(flags[size_t(g.index(x, y, z))] == 1);
    CHECK(std::count(flags.begin(), flags.end(), 1) == 8);
  }
  // a skew triangle that passes one lattice unit past a voxel corner, and one that touches it:
  // plane x + y + z = 9W - 1 misses voxel (3,3,3) (min corner sum 9W); 9W touches it
  auto marks_333 = [&](int64_t s) {
    const LatticeTriangle t{{{s - 6 * W, 3 * W, 3 * W}, {3 * W, s - 6 * W, 3 * W}, {3 * W, 3 * W, s - 6 * W}}};
    std::vector<uint8_t> flags;
    mark_boundary(g, {t}, flags);
    return flags[size_t(g.index(3, 3, 3))] == 1;
  };
  CHECK_FALSE(marks_333(9 * W - 1));
  CHECK(marks_333(9 * W));
}

TEST_CASE("voxelize: zero-area triangles mark the voxels their segment or point touches", "[voxelize]") {
  const GridSpec g = unit_grid(8);
  const int64_t W = kLatticeUnits;
  // a segment along the diagonal from voxel (1,1,1) to (5,5,5): its voxels and the ones sharing corners
  const glm::i64vec3 a(W + 32, W + 32, W + 32), b(5 * W + 32, 5 * W + 32, 5 * W + 32);
  std::vector<uint8_t> flags;
  mark_boundary(g, {LatticeTriangle{{a, b, (a + b) / int64_t(2)}}}, flags);
  for (int k = 1; k <= 5; ++k) CHECK(flags[size_t(g.index(k, k, k))] == 1);
  // it crosses voxel corners (k,k,k)·W for k = 2..5, touching the 8 voxels around each: 4·8 − 3 voxels
  CHECK(flags[size_t(g.index(2, 1, 1))] == 1);
  CHECK(flags[size_t(g.index(3, 1, 1))] == 0);
  CHECK(std::count(flags.begin(), flags.end(), 1) == 29);
  // a point strictly inside a voxel marks only that voxel
  std::vector<uint8_t> point;
  mark_boundary(g, {LatticeTriangle{{a, a, a}}}, point);
  CHECK(std::count(point.begin(), point.end(), 1) == 1);
  CHECK(point[size_t(g.index(1, 1, 1))] == 1);
}

TEST_CASE("voxelize: mark_boundary agrees with a brute-force sampler on random triangles", "[voxelize]") {
  std::mt19937 rng(2024);
  const GridSpec g = unit_grid(10);
  const int64_t top = 10 * kLatticeUnits;
  for (int trial = 0; trial < 40; ++trial) {
    LatticeTriangle t{{random_lattice_point(rng, -40, top + 40), random_lattice_point(rng, -40, top + 40),
                       random_lattice_point(rng, -40, top + 40)}};
    if (trial % 8 == 1) t.v[2] = t.v[0];                          // a segment
    if (trial % 8 == 5) t.v[1] = t.v[2] = t.v[0];                 // a point
    if (trial % 8 == 2) t.v[2] = (t.v[0] + t.v[1]) / int64_t(2);  // nearly/exactly collinear
    if (trial % 8 == 3) {                                         // small, near lattice faces
      t.v[0] = random_lattice_point(rng, 2, 8) * kLatticeUnits;
      t.v[1] = t.v[0] + random_lattice_point(rng, -70, 70);
      t.v[2] = t.v[0] + random_lattice_point(rng, -70, 70);
    }
    std::vector<uint8_t> flags;
    mark_boundary(g, {t}, flags);
    std::set<int64_t> must, near;
    sample_triangle(g, t, must, near);
    INFO("trial " << trial);
    for (int64_t i : must) REQUIRE(flags[size_t(i)] == 1);
    for (int64_t i = 0; i < g.count(); ++i) {
      if (!flags[size_t(i)]) continue;
      REQUIRE(near.count(i) == 1);
      const glm::dvec3 centre = (glm::dvec3(g.coord(i)) + 0.5) * double(kLatticeUnits);
      REQUIRE(distance_to_triangle(centre, glm::dvec3(t.v[0]), glm::dvec3(t.v[1]), glm::dvec3(t.v[2])) <=
              std::sqrt(3.0) / 2 * double(kLatticeUnits) + 1e-6);
    }
  }
}

TEST_CASE("voxelize: columns through shared edges and vertices are counted once", "[voxelize]") {
  // Vertices on voxel centres put many columns exactly on edges and vertices of the projection.
  const GridSpec g = unit_grid(16);
  auto at_centre = [](int x, int y, int z) { return glm::vec3(x + 0.5f, y + 0.5f, z + 0.5f); };
  TriMesh octa;
  const int c = 8, r = 5;
  octa.positions = {at_centre(c + r, c, c), at_centre(c - r, c, c), at_centre(c, c + r, c),
                    at_centre(c, c - r, c), at_centre(c, c, c + r), at_centre(c, c, c - r)};
  for (unsigned sx = 0; sx < 2; ++sx)
    for (unsigned sy = 0; sy < 2; ++sy)
      for (unsigned sz = 0; sz < 2; ++sz) {
        glm::uvec3 t(sx, 2 + sy, 4 + sz);
        if ((sx + sy + sz) % 2 == 1) std::swap(t.y, t.z);  // outward orientation
        octa.triangles.push_back(t);
      }
  TriMesh cube = box_mesh(glm::dvec3(3.5), glm::dvec3(11.5));  // corners on voxel centres
  cube.triangles.push_back({0, 7, 7});                         // a repeated index: dropped by snap_triangles
  REQUIRE(snap_triangles(g, cube).size() == 12);
  struct Case {
    const TriMesh* mesh;
    std::function<double(glm::dvec3)> f;  // < 0 strictly inside, > 0 strictly outside
  };
  const Case cases[] = {
      {&octa, [&](glm::dvec3 p) { return std::abs(p.x - c) + std::abs(p.y - c) + std::abs(p.z - c) - r; }},
      {&cube,
       [&](glm::dvec3 p) {
         return std::max({std::abs(p.x - 7), std::abs(p.y - 7), std::abs(p.z - 7)}) - 4;
       }},
  };
  for (const Case& k : cases) {
    const auto tris = snap_triangles(g, *k.mesh);
    const auto votes = interior_votes(g, tris);
    const AxisWinding windings[] = {axis_winding(g, tris, 0), axis_winding(g, tris, 1), axis_winding(g, tris, 2)};
    for (int64_t i = 0; i < g.count(); ++i) {
      const double f = k.f(glm::dvec3(g.coord(i)));  // voxel centre minus 0.5, as the meshes are
      INFO("voxel " << i);
      if (f == 0) continue;  // on the surface
      REQUIRE(votes[size_t(i)] == (f < 0 ? 3 : 0));
      // exactly one crossing per sheet: the winding is exactly 1 inside, 0 outside, on every axis
      for (const AxisWinding& w : windings) {
        REQUIRE(w.from_below[size_t(i)] == (f < 0 ? 1 : 0));
        REQUIRE(w.from_above[size_t(i)] == (f < 0 ? 1 : 0));
      }
    }
  }
}

TEST_CASE("voxelize: a mesh sticking out of the grid still fills the part inside it", "[voxelize]") {
  // crossings before the first voxel centre (even below the grid) and past the last one
  const GridSpec g = unit_grid(12);
  const glm::dvec3 lo(-3.3, 0.2, -0.1), hi(4.4, 14.7, 13.1);
  const TriMesh box = box_mesh(lo, hi);
  const auto votes = interior_votes(g, snap_triangles(g, box));
  const auto occupancy = voxelize_occupancy(g, box);
  for (int64_t i = 0; i < g.count(); ++i) {
    const glm::dvec3 c = glm::dvec3(g.coord(i)) + 0.5;
    const bool inside = glm::all(glm::greaterThan(c, lo)) && glm::all(glm::lessThan(c, hi));
    INFO("voxel " << i);
    REQUIRE(votes[size_t(i)] == (inside ? 3 : 0));
    // the box covers every y and z layer (the face y = 0.2 makes layer 0 Boundary) and x up to 4.4
    REQUIRE(occupancy[size_t(i)] == (g.coord(i).x <= 4 ? 1 : 0));
  }
}

TEST_CASE("voxelize: occupancy is boundary or interior of the skin classification", "[voxelize]") {
  const TriMesh ring = torus(1.0, 0.35, 32, 16);
  const GridSpec g = grid_for(ring, 40);
  const auto classes = voxelize_skin(g, ring);
  const auto occupancy = voxelize_occupancy(g, ring);
  REQUIRE(occupancy.size() == classes.size());
  for (size_t i = 0; i < classes.size(); ++i) REQUIRE(occupancy[i] == (classes[i] != VoxelClass::Exterior ? 1 : 0));
}

TEST_CASE("voxelize: progress is reported in order and ends at one", "[voxelize]") {
  const TriMesh sphere = uv_sphere(1.0, 48, 24);
  const GridSpec g = grid_for(sphere, 48);
  std::vector<double> seen;
  voxelize_skin(g, sphere, [&](double f) { seen.push_back(f); });
  REQUIRE(seen.size() >= 10);
  CHECK(std::is_sorted(seen.begin(), seen.end()));
  CHECK(seen.front() >= 0.0);
  CHECK(seen.back() == 1.0);
}

TEST_CASE("voxelize: a vertex far outside the grid, or a grid too big for int64, is refused", "[voxelize]") {
  TriMesh m = box_mesh(glm::dvec3(-1), glm::dvec3(1));
  const GridSpec g = grid_for(m, 32);
  m.positions[3] = glm::vec3(1e6f, 0.f, 0.f);
  REQUIRE_THROWS_AS(snap_triangles(g, m), Error);
  std::vector<uint8_t> flags;
  const LatticeTriangle far{{{0, 0, 0}, {kLatticeLimit + 1, 0, 0}, {0, 1, 0}}};
  REQUIRE_THROWS_AS(mark_boundary(g, {far}, flags), Error);
  REQUIRE_THROWS_AS(interior_votes(g, {far}), Error);
  GridSpec huge = unit_grid(8);
  huge.dims.y = kMaxGridDim + 1;
  REQUIRE_THROWS_AS(interior_votes(huge, {}), Error);
}

// ---- occupancy on the mesh's window ----

namespace {
// The whole-grid occupancy, without a window: the specification voxelize_occupancy must equal.
std::vector<uint8_t> whole_grid_occupancy(const GridSpec& g, const TriMesh& mesh) {
  const auto tris = snap_triangles(g, mesh);
  std::vector<uint8_t> f;
  mark_boundary(g, tris, f);
  const auto votes = interior_votes(g, tris);
  for (size_t i = 0; i < f.size(); ++i) f[i] = (f[i] || interior_by_votes(votes[i])) ? 1 : 0;
  return f;
}
TriMesh moved(TriMesh m, const glm::dvec3& scale, const glm::dvec3& offset) {
  for (auto& p : m.positions) p = glm::vec3(glm::dvec3(p) * scale + offset);
  return m;
}
}  // namespace

TEST_CASE("voxelize: occupancy on the mesh's window equals the whole grid's, bit for bit", "[voxelize]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const GridSpec g = [] {
    GridSpec s;
    s.origin = glm::dvec3(-1.25, 0.5, 2.0);
    s.width = 0.5;
    s.dims = glm::ivec3(23, 31, 19);
    return s;
  }();
  const glm::dvec3 size = glm::dvec3(g.dims) * g.width;
  const TriMesh shapes[] = {uv_sphere(1.0, 20, 10), torus(1.0, 0.4, 24, 12), box_mesh(glm::dvec3(-1), glm::dvec3(1))};
  int windowed = 0, clipped = 0, missed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const TriMesh& shape = shapes[trial % 3];
    const glm::dvec3 scale(0.5 + 3 * u(rng), 0.5 + 3 * u(rng), 0.5 + 3 * u(rng));
    // centres from a bit outside the grid to a bit past it, so meshes stick out or miss it
    glm::dvec3 centre = g.origin + glm::dvec3(u(rng) * 1.4 - 0.2, u(rng) * 1.4 - 0.2, u(rng) * 1.4 - 0.2) * size;
    if (trial % 5 == 0)
      centre = g.origin + glm::round((centre - g.origin) / g.width) * g.width;  // faces on voxel planes
    const TriMesh m = moved(shape, trial % 5 == 0 ? glm::dvec3(2 * g.width) : scale, centre);
    const GridWindow w = mesh_window(g, snap_triangles(g, m));
    windowed += !w.empty() && w.grid.count() < g.count();
    clipped += !w.empty() &&
               (glm::any(glm::equal(w.first, glm::ivec3(0))) || glm::any(glm::equal(w.first + w.grid.dims, g.dims)));
    missed += w.empty();
    INFO("trial " << trial);
    REQUIRE(voxelize_occupancy(g, m) == whole_grid_occupancy(g, m));
    // the window form visits exactly the occupied voxels, in increasing order
    const WindowOccupancy occ = voxelize_occupancy_window(g, m);
    std::vector<int64_t> visited, expected;
    occ.for_each_occupied(g, [&](int64_t i) { visited.push_back(i); });
    const auto whole = whole_grid_occupancy(g, m);
    for (size_t i = 0; i < whole.size(); ++i)
      if (whole[i]) expected.push_back(int64_t(i));
    REQUIRE(visited == expected);
  }
  // the trials covered small windows, windows clipped by the grid, and meshes that miss it
  CHECK(windowed > 20);
  CHECK(clipped > 10);
  CHECK(missed > 0);
}

TEST_CASE("voxelize: a mesh's window is its lattice box plus one voxel, clipped to the grid", "[voxelize]") {
  const GridSpec g = unit_grid(20);
  // a box with faces exactly on voxel planes x = 4 and x = 7: touching voxels 3 and 7 count
  const GridWindow w = mesh_window(g, snap_triangles(g, box_mesh(glm::dvec3(4, 5, 6), glm::dvec3(7, 8, 9))));
  CHECK(w.first == glm::ivec3(3, 4, 5));
  CHECK(w.grid.dims == glm::ivec3(6, 6, 6));
  CHECK(w.grid.origin == glm::dvec3(3, 4, 5));
  // clipped at both ends of x, and one that misses the grid entirely
  const GridWindow c = mesh_window(g, snap_triangles(g, box_mesh(glm::dvec3(-5, 1, 1), glm::dvec3(25, 2.5, 2.5))));
  CHECK(c.first == glm::ivec3(0, 0, 0));
  CHECK(c.grid.dims == glm::ivec3(20, 4, 4));
  CHECK(mesh_window(g, snap_triangles(g, box_mesh(glm::dvec3(30), glm::dvec3(31)))).empty());
  CHECK(voxelize_occupancy(g, box_mesh(glm::dvec3(30), glm::dvec3(31))) == std::vector<uint8_t>(8000, 0));
}
