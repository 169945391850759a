#include "cpu/heat_weights.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/cotan_laplacian.hpp"

namespace aiw {

namespace {

// Per vertex: H(v) and the bones that share p(v), from the distance rows: the nearest within the tie (`chosen`),
// less those the vertex cannot see (`bone`).
struct Nearest {
  std::vector<double> h;                      // c(v) / d(v)^2, d in mesh units, c(v) the seen nearest bones
  std::vector<std::vector<uint32_t>> bone;    // the nearest bones the vertex sees
  std::vector<std::vector<uint32_t>> chosen;  // the nearest bones
};

Nearest nearest_bones(const std::vector<double>& distances, const std::vector<double>& selection, size_t nv, size_t nb,
                      double width, const HeatConstants& k) {
  Nearest out;
  out.h.assign(nv, 0.0);
  out.chosen.resize(nv);
  std::vector<size_t> unreached;
  const std::vector<double>& choice = selection.empty() ? distances : selection;
  for (size_t v = 0; v < nv; ++v) {
    const double* row = &choice[v * nb];
    const double best = *std::min_element(row, row + nb);
    if (!std::isfinite(best)) {
      unreached.push_back(v);
      continue;
    }
    double d = std::numeric_limits<double>::infinity();  // the distance through the body of the chosen bones
    for (size_t b = 0; b < nb; ++b)
      if (row[b] <= best * (1.0 + k.tie)) {
        out.chosen[v].push_back(uint32_t(b));
        d = std::min(d, distances[v * nb + b]);
      }
    d = std::max(d, k.min_distance) * width;
    out.h[v] = k.c * double(out.chosen[v].size()) / (d * d);
  }
  if (!unreached.empty()) fail_unreached_vertices(unreached);
  out.bone = out.chosen;
  return out;
}

// Blender's visibility: a nearest bone the vertex cannot see gives it no heat, and a vertex that sees none of its
// nearest bones gets H = 0 (its weights come from its neighbours: a lower jaw behind an open mouth). A connected
// part of the skin in which no vertex sees its nearest bones keeps them all (it would have no heat at all).
void drop_hidden(const TriMesh& mesh, const BoneVisible& visible, int threads, Nearest& near) {
  const size_t nv = near.h.size();
  std::vector<std::vector<uint32_t>> seen(nv);
  parallel_for(
      nv, threads,
      [&](size_t v) {
        for (uint32_t b : near.chosen[v])
          if (visible(v, b)) seen[v].push_back(b);
      },
      256);
  const std::vector<uint32_t> part = surface_parts(mesh);
  std::vector<char> lit(nv, 0);  // per part (its label)
  for (size_t v = 0; v < nv; ++v)
    if (!seen[v].empty()) lit[part[v]] = 1;
  for (size_t v = 0; v < nv; ++v) {
    if (!lit[part[v]] || seen[v].size() == near.chosen[v].size()) continue;
    near.h[v] *= double(seen[v].size()) / double(near.chosen[v].size());
    near.bone[v] = std::move(seen[v]);
  }
}

// (L + 4 A H): the symmetric form of Blender's row-scaled system L / (4 A) + H (its vertex areas are twice the
// mixed Voronoi ones and it divides by 2 A). A vertex on no triangle gets the identity row (w = p there).
Eigen::SparseMatrix<double> heat_matrix(const CotanLaplacian& lap, const Nearest& near) {
  const size_t nv = lap.area.size();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(lap.entries.size() + nv);
  for (const auto& e : lap.entries) t.emplace_back(int(e.row), int(e.col), e.value);
  for (size_t v = 0; v < nv; ++v) t.emplace_back(int(v), int(v), lap.area[v] > 0 ? 4.0 * lap.area[v] * near.h[v] : 1.0);
  Eigen::SparseMatrix<double> m{Eigen::Index(nv), Eigen::Index(nv)};
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

// The kept weight of one solution value: clamped to 1, faded between fade and keep, 0 below.
double kept(double s, const HeatConstants& k) {
  if (s > k.keep) return std::min(s, 1.0);
  if (s > k.fade) return (s - k.fade) * (k.keep / (k.keep - k.fade));
  return 0.0;
}

// The `max_influences` largest of a vertex's kept (weight, bone) values (ties: lower bone first), normalised.
VertexWeights top_influences(std::vector<std::pair<float, uint16_t>>& r, int max_influences) {
  std::sort(r.begin(), r.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  return normalised_top(std::min<int>(int(r.size()), max_influences),
                        [&](int k) { return std::pair<uint16_t, double>(r[size_t(k)].second, r[size_t(k)].first); });
}

}  // namespace

std::vector<VertexWeights> heat_weights(const TriMesh& mesh, const std::vector<double>& distances,
                                        const std::vector<double>& selection, int bones, double voxel_width,
                                        int max_influences, int threads, const BoneVisible& visible,
                                        const HeatConstants& constants) {
  const size_t nv = mesh.positions.size(), nb = size_t(bones);
  Nearest near = nearest_bones(distances, selection, nv, nb, voxel_width, constants);
  if (visible) drop_hidden(mesh, visible, threads, near);
  const CotanLaplacian lap = cotan_laplacian(mesh);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(heat_matrix(lap, near));
  if (solver.info() != Eigen::Success) return {};
  std::vector<float> solution(nv * nb, 0.0f);  // vertex-major
  std::atomic<bool> finite{true};
  std::vector<std::vector<uint32_t>> warmed(nb);  // per bone: the vertices it is a nearest bone of
  for (size_t v = 0; v < nv; ++v)
    for (uint32_t b : near.bone[v]) warmed[b].push_back(uint32_t(v));
  parallel_for(nb, threads, [&](size_t b) {
    if (warmed[b].empty()) return;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(int(nv));
    for (uint32_t v : warmed[b]) {
      const double p = 1.0 / double(near.bone[v].size());
      rhs[int(v)] = lap.area[v] > 0 ? 4.0 * lap.area[v] * near.h[v] * p : p;
    }
    const Eigen::VectorXd x = solver.solve(rhs);
    if (!x.allFinite()) finite = false;
    for (size_t v = 0; v < nv; ++v)
      if (std::isfinite(distances[v * nb + b])) solution[v * nb + b] = float(kept(x[int(v)], constants));
  });
  if (!finite) return {};
  std::vector<VertexWeights> out(nv);
  std::vector<std::pair<float, uint16_t>> row;
  for (size_t v = 0; v < nv; ++v) {
    row.clear();
    for (size_t b = 0; b < nb; ++b)
      if (solution[v * nb + b] > 0) row.emplace_back(solution[v * nb + b], uint16_t(b));
    if (row.empty())  // every solution faded out here: the nearest bones, as p
      for (uint32_t b : near.chosen[v]) row.emplace_back(1.0f, uint16_t(b));
    out[v] = top_influences(row, max_influences);
  }
  return out;
}

}  // namespace aiw
