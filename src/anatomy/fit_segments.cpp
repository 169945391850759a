#include "anatomy/fit_segments.hpp"

#include <algorithm>
#include <cmath>

#include "anatomy/girth.hpp"
#include "core/error.hpp"

namespace aiw {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The template's radii where template point p lies along segment `seg` (its own stations, interpolated).
std::array<double, kHalfAxes> template_radii_at(const TemplateSkeleton& t, const TemplateSegment& seg,
                                                const glm::dvec3& p) {
  const SegmentFrame f = template_segment_frame(t, seg);
  const double s = glm::dot(p - f.origin, f.axis) / f.length;
  const auto& st = seg.stations;
  if (s <= st.front()) return seg.radii.front();
  if (s >= st.back()) return seg.radii.back();
  size_t i = 0;
  while (st[i + 1] < s) ++i;
  const double w = (s - st[i]) / (st[i + 1] - st[i]);
  std::array<double, kHalfAxes> r{};
  for (int h = 0; h < kHalfAxes; ++h)
    r[size_t(h)] = (1 - w) * seg.radii[i][size_t(h)] + w * seg.radii[i + 1][size_t(h)];
  return r;
}

struct Builder {
  const TemplateSkeleton& t;
  Landmarks& L;
  glm::dvec3 up, anterior;
  const GridSpec& grid;
  const std::function<bool(const glm::ivec3&)>& solid;

  // Frames and the along scale between landmarks `from` and `to`; false when the character lacks one.
  bool base(const TemplateSegment& seg, const std::string& from, const std::string& to, SegmentMap& m) const {
    if (!L.count(from) || !L.count(to) || !t.joints.count(from) || !t.joints.count(to)) return false;
    const bool ref_up = seg.reference == "up";
    m.name = seg.name, m.from = from, m.to = to;
    m.tf = segment_frame(t.joint(from), t.joint(to), ref_up ? kTemplateUp : kTemplateAnterior,
                         ref_up ? kTemplateAnterior : kTemplateUp);
    m.cf = segment_frame(L.at(from).p, L.at(to).p, ref_up ? up : anterior, ref_up ? anterior : up);
    m.along = m.cf.length / m.tf.length;
    return m.cf.length > 0 && m.tf.length > 0;
  }

  void uniform(SegmentMap& m, double s) const {
    m.mode = "uniform", m.along = s, m.t = {0.5}, m.scale = {{s, s, s, s}};
  }

  void girth(const TemplateSegment& seg, SegmentMap& m) const {
    m.mode = "girth";
    m.t = seg.stations;
    double max_r = 0;
    for (const auto& r : seg.radii) max_r = std::max({max_r, r[0], r[1], r[2], r[3]});
    std::vector<std::array<double, kHalfAxes>> raw;
    for (double st : m.t) {
      const auto rt = template_radii_at(t, seg, m.tf.world({st * m.tf.length, 0, 0}));
      const auto rc = station_radii(grid, solid, m.cf, st, 2.5 * max_r * m.along, RayRule::FirstExit);
      std::array<double, kHalfAxes> s{};
      for (int h = 0; h < kHalfAxes; ++h)
        s[size_t(h)] = rc[size_t(h)] > 0 && rt[size_t(h)] > 0 ? rc[size_t(h)] / rt[size_t(h)] : 0;
      raw.push_back(s);
    }
    m.scale = raw;
    for (int h = 0; h < kHalfAxes; ++h) {
      std::vector<double> valid;
      for (auto& s : raw)
        if (s[size_t(h)] > 0) valid.push_back(std::clamp(s[size_t(h)], 0.5 * m.along, 2.0 * m.along));
      const double med = valid.empty() ? m.along : median(valid);
      for (size_t i = 0; i < raw.size(); ++i) {
        const double v = raw[i][size_t(h)] > 0 ? std::clamp(raw[i][size_t(h)], 0.5 * m.along, 2.0 * m.along) : med;
        m.scale[i][size_t(h)] = std::clamp(v, 0.7 * med, 1.4 * med);
      }
    }
  }

  // A joint's offset from the torso's axis along the lateral half-axis h (2: +v, 3: -v), character over
  // template (the side whose template joint lies on that half-axis); 0 when the rig lacks it.
  double side_ratio(const SegmentMap& m, int h, const std::string& joint) const {
    for (const char* side : {"_r", "_l"}) {
      const std::string j = joint + side;
      if (!L.count(j) || !t.joints.count(j)) continue;
      const double tz = m.tf.local(t.joint(j)).z, cz = m.cf.local(L.at(j).p).z;
      if ((tz >= 0) == (h == 2) && tz * cz > 0) return cz / tz;
    }
    return 0;
  }

  // The trunk's bones are no wider than its joints say: caps each lateral scale of the torso at the ratio
  // of that side's joint offsets (the shoulder joint at the top, the hip joint at the bottom, linear
  // between; the one the rig has when it lacks the other). A side ray that runs on through an arm hanging
  // against the chest, a sleeve or fat would otherwise widen the rib cage under the shoulder blade.
  void cap_torso_sides(SegmentMap& m) const {
    for (int h : {2, 3}) {
      const double top = side_ratio(m, h, "gh"), bottom = side_ratio(m, h, "hip");
      if (top <= 0 && bottom <= 0) continue;
      for (size_t i = 0; i < m.t.size(); ++i) {
        const double cap = top <= 0 ? bottom : bottom <= 0 ? top : bottom + m.t[i] * (top - bottom);
        m.scale[i][size_t(h)] = std::min(m.scale[i][size_t(h)], cap);
      }
    }
  }

  // The torso's lateral scale at its ends from the spans of the hip and shoulder joints.
  void torso_ends(SegmentMap& m) const {
    auto span = [&](const std::string& r, const std::string& l) {
      return L.count(r) && L.count(l) ? glm::length(L.at(r).p - L.at(l).p) / glm::length(t.joint(r) - t.joint(l)) : 0.0;
    };
    const double hips = span("hip_r", "hip_l"), shoulders = span("gh_r", "gh_l");
    if (hips > 0) {
      auto s = m.scale.front();
      s[2] = s[3] = std::clamp(hips, 0.5 * m.along, 2.0 * m.along);
      m.t.insert(m.t.begin(), 0.0), m.scale.insert(m.scale.begin(), s);
    }
    if (shoulders > 0) {
      auto s = m.scale.back();
      s[2] = s[3] = std::clamp(shoulders, 0.5 * m.along, 2.0 * m.along);
      m.t.push_back(1.0), m.scale.push_back(s);
    }
  }
};

const TemplateSegment& seg_of(const TemplateSkeleton& t, const std::string& name) {
  const TemplateSegment* s = t.segment(name);
  if (!s) fail(ErrorKind::Input, t.dir + "/template.json: no segment '" + name + "'");
  return *s;
}

double round3(double v) {
  return v == 0 ? 0
                : std::round(v * 1e6 / std::pow(10.0, std::floor(std::log10(std::abs(v))))) *
                      std::pow(10.0, std::floor(std::log10(std::abs(v)))) / 1e6;
}

}  // namespace

std::array<double, kHalfAxes> SegmentMap::scale_at(double s) const {
  if (s <= t.front()) return scale.front();
  if (s >= t.back()) return scale.back();
  size_t i = 0;
  while (t[i + 1] < s) ++i;
  const double w = (s - t[i]) / (t[i + 1] - t[i]);
  std::array<double, kHalfAxes> r{};
  for (int h = 0; h < kHalfAxes; ++h) r[size_t(h)] = (1 - w) * scale[i][size_t(h)] + w * scale[i + 1][size_t(h)];
  return r;
}

glm::dvec3 SegmentMap::apply(const glm::dvec3& p) const {
  const glm::dvec3 l = tf.local(p);
  const auto s = scale_at(l.x / tf.length);
  return cf.world({l.x * along, l.y * (l.y >= 0 ? s[0] : s[1]), l.z * (l.z >= 0 ? s[2] : s[3])});
}

nlohmann::json SegmentMap::to_json() const {
  nlohmann::json sc = nlohmann::json::array();
  for (size_t i = 0; i < t.size(); ++i)
    sc.push_back({{"t", round3(t[i])},
                  {"+u", round3(scale[i][0])},
                  {"-u", round3(scale[i][1])},
                  {"+v", round3(scale[i][2])},
                  {"-v", round3(scale[i][3])}});
  return {{"from", from}, {"to", to}, {"mode", mode}, {"along", round3(along)}, {"across", sc}};
}

SegmentMaps build_segment_maps(const TemplateSkeleton& t, Landmarks& L, const glm::dvec3& up,
                               const glm::dvec3& anterior, const GridSpec& grid,
                               const std::function<bool(const glm::ivec3&)>& solid) {
  const Builder b{t, L, up, anterior, grid, solid};
  SegmentMaps maps;
  SegmentMap torso;
  const std::string lower = L.count("hip_mid") ? "hip_mid" : "t12", upper = L.count("neck_base") ? "neck_base" : "t1";
  // The template's girth of the torso between exactly these joints (the T12-T1 one, when the rig's are there).
  const TemplateSegment& torso_seg = seg_of(t, lower == "t12" && upper == "t1" ? "torso_t12" : "torso");
  if (!b.base(torso_seg, lower, upper, torso)) return maps;  // no torso: nothing can be placed
  torso.name = "torso";
  b.girth(torso_seg, torso);
  b.cap_torso_sides(torso);
  b.torso_ends(torso);
  maps["torso"] = torso;
  for (const char* side : {"_r", "_l"}) {
    const std::string s = side;
    L["sc" + s] = {torso.apply(t.joint("sc" + s)), "torso map"};
    SegmentMap m;
    if (b.base(seg_of(t, "girdle" + s), "sc" + s, "gh" + s, m)) {
      b.uniform(m, m.along);
      const auto ts = torso.scale_at(0.85);
      m.mode = "girdle", m.scale = {{ts[0], ts[1], m.along, m.along}};
      maps[m.name] = m;
    }
    for (const char* limb : {"upper_arm", "forearm", "thigh", "shank"}) {
      const TemplateSegment& seg = seg_of(t, limb + s);
      SegmentMap lm;
      if (b.base(seg, seg.from, seg.to, lm)) b.girth(seg, lm), maps[lm.name] = lm;
    }
    for (const char* end : {"hand", "foot"}) {
      const TemplateSegment& seg = seg_of(t, end + s);
      SegmentMap em;
      if (b.base(seg, seg.from, seg.to, em)) b.uniform(em, em.along), maps[em.name] = em;
    }
  }
  SegmentMap neck, head;
  if (b.base(seg_of(t, "neck"), "neck_base", "head", neck)) b.girth(seg_of(t, "neck"), neck), maps["neck"] = neck;
  if (b.base(seg_of(t, "head"), "head", "head_top", head)) {
    b.girth(seg_of(t, "head"), head);
    std::vector<double> mid;
    for (size_t i = 0; i < head.t.size(); ++i)
      if (head.t[i] > 0.25 && head.t[i] < 0.75) mid.insert(mid.end(), head.scale[i].begin(), head.scale[i].end());
    b.uniform(head, std::clamp(median(mid), 0.6 * torso.along, 2.0 * torso.along));
    maps["head"] = head;
  }
  return maps;
}

}  // namespace aiw
