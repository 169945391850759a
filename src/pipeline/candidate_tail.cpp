// The weight of the bones a K-nearest row leaves out, for Eq. 2's prune (candidate_tail.hpp).
#include "pipeline/candidate_tail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "cpu/nearest_bones.hpp"
#include "cpu/reverse_search.hpp"

namespace aiw {
namespace {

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
