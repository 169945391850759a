// The weight of the bones a K-nearest row leaves out, for Eq. 2's prune (candidate_tail.hpp).
#include "pipeline/candidate_tail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/nearest_bones.hpp"

namespace aiw {
namespace {

// Fixed-point units a path must cost per voxel width of straight-line length (candidate_tail.hpp).
constexpr double kUnitsPerWidthAtLeast = double(kDistanceUnits) - 0.5;
constexpr size_t kChunk = 64;  // source voxels per bounding box of the nearest-source search

// A bone's source voxels in chunks of consecutive compact indices (bricks: compact order is brick order), each
// with its bounding box, so that the nearest source to a point skips the chunks that cannot hold it.
struct SourceChunks {
  std::vector<glm::ivec3> coord;
  std::vector<std::pair<glm::ivec3, glm::ivec3>> box;  // per chunk: min, max
};

SourceChunks source_chunks(const TraversalGraph& g, std::vector<uint32_t> src) {
  std::sort(src.begin(), src.end());
  SourceChunks out;
  for (uint32_t s : src) out.coord.push_back(g.coord_of(s));
  for (size_t i = 0; i < out.coord.size(); i += kChunk) {
    glm::ivec3 lo = out.coord[i], hi = out.coord[i];
    for (size_t j = i; j < std::min(out.coord.size(), i + kChunk); ++j)
      lo = glm::min(lo, out.coord[j]), hi = glm::max(hi, out.coord[j]);
    out.box.emplace_back(lo, hi);
  }
  return out;
}

// Squared straight-line distance (voxel widths) from c to the nearest source, or +inf without sources.
double nearest_source_sq(const SourceChunks& s, const glm::ivec3& c) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < s.box.size(); ++k) {
    const glm::dvec3 gap = glm::dvec3(glm::max(glm::ivec3(0), glm::max(s.box[k].first - c, c - s.box[k].second)));
    if (glm::dot(gap, gap) >= best) continue;
    for (size_t j = k * kChunk; j < std::min(s.coord.size(), (k + 1) * kChunk); ++j) {
      const glm::dvec3 d = glm::dvec3(s.coord[j] - c);
      best = std::min(best, glm::dot(d, d));
    }
  }
  return best;
}

// One vertex: its row's weights and the left-out bones with a lower bound of their distance (units).
struct VertexTail {
  std::vector<double> w;                          // per bone, Eq. 2 of the row (0 off the row)
  std::vector<std::pair<uint32_t, double>> left;  // (bone, lower bound of D_b in units)
};

double weight_at(double units, double offset, double alpha) {
  return eq2_weight(units / kDistanceUnits + offset, alpha);
}

// The prune's kept count of cpu/weights.cpp's select_top for row weights `w` and `tail` added to their sum.
int kept_count(const std::vector<double>& w, double tail, const WeightOptions& o, std::vector<double>& top) {
  double sum = 0;
  top.clear();
  for (double x : w) {
    sum += x;
    if (x > 0) top.push_back(x);
  }
  sum += tail;
  std::sort(top.begin(), top.end(), std::greater<double>());
  return pruned_count(int(top.size()), sum, o, [&](int r) { return top[size_t(r)]; });
}

class Context {
 public:
  explicit Context(const LeftOutInput& in) : in_(in), p_(*in.problem) {
    for (const auto& s : p_.sources) chunks_.push_back(source_chunks(*p_.graph, s));
  }

  VertexTail vertex(size_t v) const {
    const size_t nb = p_.bones();
    VertexTail t;
    t.w.assign(nb, 0.0);
    const glm::ivec3 c = p_.graph->coord_of(uint32_t((*in_.sample)[v]));
    const std::vector<char>* allowed = in_.allowed.empty() ? nullptr : &in_.allowed[size_t((*in_.joint_set)[v])];
    for (size_t b = 0; b < nb; ++b) {
      const uint32_t d = (*in_.sampled)[v * nb + b];
      if (d != kUnreached) {
        t.w[b] = weight_at(double(d), (*in_.offsets)[v], in_.weights.alpha);
        continue;
      }
      if (allowed && !(*allowed)[b]) continue;
      const double line = std::sqrt(nearest_source_sq(chunks_[b], c)) * kUnitsPerWidthAtLeast;
      if (!std::isfinite(line)) continue;  // a bone without sources reaches nothing
      t.left.emplace_back(uint32_t(b), std::max(double((*in_.kth)[v]), std::floor(line)));
    }
    return t;
  }

  double bound(const VertexTail& t, size_t v) const {
    double sum = 0;
    for (const auto& [b, at_least] : t.left) sum += weight_at(at_least, (*in_.offsets)[v], in_.weights.alpha);
    return sum;
  }

  const LeftOutInput& in_;
  const DistanceProblem& p_;
  std::vector<SourceChunks> chunks_;
};

// A Dijkstra backwards from one voxel over one metric group's costs (candidate_tail.hpp): R(x) is the cost of
// the cheapest path from x to the start, so a step from x back to its neighbour y costs entering x. Settled
// one level (kDistanceUnits) at a time; every step costs at least one level, so after level L every voxel
// with R < (L + 1) units is settled and final, and a bone's D_b is the least R of its source voxels settled in
// the first level that holds one (a level's voxels come in any order).
struct ReverseSearch {
  const DistanceProblem& p;
  const std::vector<std::array<uint32_t, 3>>& costs;
  std::vector<std::pair<uint32_t, uint32_t>> sources;  // (voxel, bone) of the group's bones, sorted
  std::vector<uint32_t> dist, touched, current;
  std::vector<uint8_t> done;  // per voxel: bit 0 settled, bit 1 a source of the group's bones
  std::vector<std::vector<uint32_t>> bucket;
  size_t queued = 0;
  uint64_t level = 0, settled = 0;

  ReverseSearch(const DistanceProblem& problem, const std::vector<uint32_t>& group)
      : p(problem), costs(problem.class_costs[group[0]]), dist(problem.graph->size(), kUnreached),
        done(problem.graph->size(), 0) {
    for (uint32_t b : group)
      for (uint32_t s : p.sources[b]) sources.emplace_back(s, b);
    std::sort(sources.begin(), sources.end());
    for (const auto& [voxel, bone] : sources) done[voxel] = 2;
    uint32_t max_cost = 0;
    for (const auto& x : costs) max_cost = std::max({max_cost, x[0], x[1], x[2]});
    bucket.resize(max_cost / kDistanceUnits + 2);
  }

  void offer(uint32_t w, uint64_t d) {
    if (d >= dist[w]) return;
    if (d >= kUnreached) fail(ErrorKind::Bind, "an anatomic distance overflowed the 32-bit fixed point");
    if (dist[w] == kUnreached) touched.push_back(w);
    dist[w] = uint32_t(d);
    bucket[(d / kDistanceUnits) % bucket.size()].push_back(w);
    ++queued;
  }

  void start(uint32_t v) {
    for (uint32_t x : touched) dist[x] = kUnreached, done[x] &= 2;
    for (auto& b : bucket) b.clear();
    touched.clear();
    queued = 0;
    level = 0;
    offer(v, 0);
  }

  // Settles level `level` and moves to the next; found(bone, D) for each source voxel settled there.
  template <class Found>
  void advance(Found found) {
    const auto& offs = neighbor_offsets(p.neighbors);
    int32_t nbr[26];
    current.swap(bucket[level % bucket.size()]);
    queued -= current.size();
    for (uint32_t x : current) {
      if (done[x] & 1 || dist[x] / kDistanceUnits != level) continue;
      done[x] |= 1;
      ++settled;
      if (done[x] & 2) {  // a source voxel
        const auto range = std::equal_range(sources.begin(), sources.end(), std::make_pair(x, 0u),
                                            [](const auto& a, const auto& b) { return a.first < b.first; });
        for (auto it = range.first; it != range.second; ++it) found(it->second, dist[x]);
      }
      p.graph->neighbors(x, p.neighbors, nbr);
      for (size_t n = 0; n < offs.size(); ++n)
        if (nbr[n] >= 0 && !(done[nbr[n]] & 1))
          offer(uint32_t(nbr[n]), uint64_t(dist[x]) + costs[p.graph->muscle_class[x]][offs[n].kind]);
    }
    current.clear();
    ++level;
  }
};

}  // namespace

std::vector<double> left_out_bound(const LeftOutInput& in) {
  if (in.kth->empty()) return {};
  const size_t nv = in.kth->size();
  if (in.sampled->size() != nv * in.problem->bones() || in.sample->size() != nv || in.offsets->size() != nv)
    fail(ErrorKind::Internal, "left-out weight: inputs of different sizes");
  const Context ctx(in);
  std::vector<double> out(nv, 0.0);
  for (size_t v = 0; v < nv; ++v)
    if ((*in.kth)[v] != kUnreached && (*in.sample)[v] >= 0) out[v] = ctx.bound(ctx.vertex(v), v);
  return out;
}

namespace {

// Searches vertex v's left-out bones backwards from its voxel until the prune's kept count is the same with
// the bones found and with those plus the bound of the rest; returns a left-out weight in between.
double search_vertex(const Context& ctx, std::vector<ReverseSearch>& searches, const std::vector<int>& group_of,
                     const VertexTail& t, size_t v, std::vector<double>& top) {
  const double off = (*ctx.in_.offsets)[v], alpha = ctx.in_.weights.alpha;
  std::vector<double> exact(ctx.p_.bones(), -1.0);  // per bone: D_b once found
  for (auto& s : searches) s.start(uint32_t((*ctx.in_.sample)[v]));
  for (;;) {
    bool any = false;
    for (auto& s : searches) {
      if (s.queued == 0) continue;
      any = true;
      s.advance([&](uint32_t b, uint32_t d) {  // a level's voxels come in any order: the least is D_b
        if (exact[b] < 0 || double(d) < exact[b]) exact[b] = double(d);
      });
    }
    double lo = 0, hi = 0;
    for (const auto& [b, at_least] : t.left) {
      if (exact[b] >= 0) {
        lo += weight_at(exact[b], off, alpha);
        continue;
      }
      const double reached = double(searches[size_t(group_of[b])].level) * kDistanceUnits;
      hi += weight_at(std::max(at_least, reached), off, alpha);
    }
    if (!any) return lo;  // every bone not found reaches nothing
    if (kept_count(t.w, lo, ctx.in_.weights, top) == kept_count(t.w, lo + hi, ctx.in_.weights, top)) return lo + hi;
  }
}

}  // namespace

LeftOut left_out_weight(const LeftOutInput& in) {
  LeftOut out;
  if (in.kth->empty()) return out;
  const std::vector<double> bound = left_out_bound(in);
  const Context ctx(in);
  const std::vector<std::vector<uint32_t>> groups = bones_by_metric(*in.problem);
  std::vector<int> group_of(in.problem->bones(), 0);
  for (size_t g = 0; g < groups.size(); ++g)
    for (uint32_t b : groups[g]) group_of[b] = int(g);
  out.tail.assign(bound.size(), 0.0);
  std::vector<size_t> undecided;  // vertices whose prune the bound does not decide
  std::vector<double> top;
  for (size_t v = 0; v < bound.size(); ++v) {
    out.bound_sum += bound[v];
    out.tail[v] = bound[v];  // where it decides, the same decision for every weight the bones can have
    if (bound[v] > 0 &&
        kept_count(ctx.vertex(v).w, 0, in.weights, top) != kept_count(ctx.vertex(v).w, bound[v], in.weights, top))
      undecided.push_back(v);
  }
  out.searched = undecided.size();
  // the searches, vertices interleaved over the workers (each vertex's result depends on it alone)
  const size_t workers = std::min<size_t>(undecided.size(), size_t(std::max(1, in.threads)));
  std::vector<uint64_t> settled(workers, 0);
  parallel_for(workers, int(workers), [&](size_t w) {
    std::vector<ReverseSearch> searches;
    for (const auto& g : groups) searches.emplace_back(*in.problem, g);
    std::vector<double> own_top;
    for (size_t i = w; i < undecided.size(); i += workers) {
      const size_t v = undecided[i];
      out.tail[v] = search_vertex(ctx, searches, group_of, ctx.vertex(v), v, own_top);
    }
    for (const auto& s : searches) settled[w] += s.settled;
  });
  for (uint64_t n : settled) out.settled += n;
  return out;
}

}  // namespace aiw
