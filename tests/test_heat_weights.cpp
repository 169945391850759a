// Tests of the heat weights (cpu/heat_weights.hpp), their surface operator (cpu/cotan_laplacian.hpp) and the
// choice of the bone a vertex faces away from (cpu/facing.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "cpu/cotan_laplacian.hpp"
#include "cpu/facing.hpp"
#include "cpu/heat_weights.hpp"

using namespace aiw;

namespace {

// A flat strip [0, length] x [0, 1] of nx x ny quads, two triangles each.
TriMesh strip(float length, int nx, int ny) {
  TriMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back({length * float(i) / float(nx), float(j) / float(ny), 0.0f});
  const auto at = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Two bones along the strip: bone 0 over x in [0, 3], bone 1 over x in [7, 10]; distance along x plus 0.5.
std::vector<double> two_bone_distances(const TriMesh& m) {
  std::vector<double> d;
  for (const glm::vec3& p : m.positions) {
    d.push_back(std::max(0.0, double(p.x) - 3.0) + 0.5);
    d.push_back(std::max(0.0, 7.0 - double(p.x)) + 0.5);
  }
  return d;
}

double weight_of(const VertexWeights& w, int bone) {
  for (int i = 0; i < w.count; ++i)
    if (w.bone[size_t(i)] == bone) return w.weight[size_t(i)];
  return 0.0;
}

}  // namespace

TEST_CASE("heat weights: the cotangent Laplacian's rows sum to 0 and its areas to the mesh's", "[heat]") {
  const TriMesh m = strip(10.0f, 20, 4);
  const CotanLaplacian lap = cotan_laplacian(m);
  std::vector<double> row_sum(m.positions.size(), 0.0);
  for (const auto& e : lap.entries) row_sum[e.row] += e.value;
  for (double s : row_sum) CHECK(std::abs(s) < 1e-12);
  double area = 0;
  for (double a : lap.area) area += a;
  CHECK(area == Approx(10.0).epsilon(1e-12));
  // an interior vertex of a regular right-triangle grid: edge weights 1/2 (cot 45 twice) to its axis neighbours
  size_t positive_off_diagonal = 0;
  for (const auto& e : lap.entries)
    if (e.row != e.col && e.value > 1e-12) ++positive_off_diagonal;
  CHECK(positive_off_diagonal == 0);  // no obtuse angles: every edge weight >= 0
}

TEST_CASE("heat weights: each end follows its bone and the middle blends smoothly", "[heat]") {
  const TriMesh m = strip(10.0f, 40, 4);
  const std::vector<VertexWeights> w = heat_weights(m, two_bone_distances(m), {}, 2, 1.0, 4, 1);
  REQUIRE(w.size() == m.positions.size());
  for (size_t v = 0; v < w.size(); ++v) {
    double sum = 0;
    for (int i = 0; i < w[v].count; ++i) sum += w[v].weight[size_t(i)];
    CHECK(sum == Approx(1.0).epsilon(1e-6));
    const float x = m.positions[v].x;
    if (x <= 2.0f) CHECK(weight_of(w[v], 0) > 0.95);
    if (x >= 8.0f) CHECK(weight_of(w[v], 1) > 0.95);
    if (std::abs(x - 5.0f) < 1e-4f) CHECK(weight_of(w[v], 0) == Approx(0.5).margin(0.02));  // symmetric strip
  }
  // along the bottom row, bone 0's weight never rises from one end to the other
  for (int i = 1; i <= 40; ++i) CHECK(weight_of(w[size_t(i)], 0) <= weight_of(w[size_t(i - 1)], 0) + 1e-6);
}

TEST_CASE("heat weights: the same for any number of threads, bit for bit", "[heat]") {
  const TriMesh m = strip(10.0f, 30, 3);
  std::vector<double> d = two_bone_distances(m);
  const auto one = heat_weights(m, d, {}, 2, 1.0, 4, 1), two = heat_weights(m, d, {}, 2, 1.0, 4, 2);
  REQUIRE(one.size() == two.size());
  for (size_t v = 0; v < one.size(); ++v) {
    CHECK(one[v].count == two[v].count);
    CHECK(one[v].bone == two[v].bone);
    CHECK(one[v].weight == two[v].weight);
  }
}

TEST_CASE("heat weights: a bone that may not weight a vertex gets nothing there and an unreached vertex is an error",
          "[heat]") {
  const TriMesh m = strip(10.0f, 20, 2);
  std::vector<double> d = two_bone_distances(m);
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < m.positions.size(); ++v)
    if (m.positions[v].x > 4.0f && m.positions[v].x < 6.0f) d[v * 2 + 1] = inf;  // bone 1 masked in the middle
  const auto w = heat_weights(m, d, {}, 2, 1.0, 4, 1);
  for (size_t v = 0; v < m.positions.size(); ++v)
    if (m.positions[v].x > 4.0f && m.positions[v].x < 6.0f) {
      CHECK(w[v].count == 1);
      CHECK(w[v].bone[0] == 0);
    }
  d[0] = d[1] = inf;  // vertex 0 reached by no bone
  try {
    (void)heat_weights(m, d, {}, 2, 1.0, 4, 1);
    FAIL("no error for an unreached vertex");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Bind);
    CHECK(std::string(e.what()).find("reached by no bone") != std::string::npos);
  }
}

TEST_CASE("facing: normals point out of the body, even from an inside-out mesh", "[heat]") {
  TriMesh cube;  // a unit cube around the origin, outward winding
  for (int i = 0; i < 8; ++i)
    cube.positions.push_back({i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f});
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    cube.triangles.push_back({q[0], q[1], q[2]});
    cube.triangles.push_back({q[0], q[2], q[3]});
  }
  TriMesh inverted = cube;
  for (glm::uvec3& t : inverted.triangles) std::swap(t[1], t[2]);
  for (const TriMesh* m : {&cube, &inverted}) {
    const std::vector<glm::dvec3> n = outward_vertex_normals(*m);
    for (size_t v = 0; v < n.size(); ++v) CHECK(glm::dot(n[v], glm::dvec3(m->positions[v])) > 0.8);
  }
}

TEST_CASE("facing: a vertex in a crease takes the bone it faces away from, not the nearer one", "[heat]") {
  TriMesh patch;  // a square at y = 0 facing +y (counter-clockwise seen from above)
  patch.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  patch.triangles = {{0, 2, 1}, {0, 3, 2}};
  REQUIRE(outward_vertex_normals(patch)[0].y > 0.99);
  // bone 0 below the skin (behind it), bone 1 above (across the crease), 10 % nearer, bone 2 far
  std::vector<double> d;
  for (size_t v = 0; v < 4; ++v) d.insert(d.end(), {1.0, 0.9, 5.0});
  const std::vector<std::vector<glm::dvec3>> points = {{{0, -1, 0}}, {{0, 1, 0}}, {{0, -5, 0}}};
  NearestSources sources(patch, points);
  const std::vector<double> s = facing_distances(patch, d, sources, 1.0);
  for (size_t v = 0; v < 4; ++v) {
    CHECK(s[v * 3 + 0] < s[v * 3 + 1]);
    CHECK(std::isinf(s[v * 3 + 2]));  // 5 > 3 x the nearest 0.9: no cosine makes it the nearest
  }
  const auto w = heat_weights(patch, d, s, 3, 1.0, 4, 1);
  for (const auto& x : w) CHECK(weight_of(x, 0) > 0.99);
  const auto plain = heat_weights(patch, d, {}, 3, 1.0, 4, 1);  // without facing: the nearer bone
  for (const auto& x : plain) CHECK(weight_of(x, 1) > 0.99);
}
