#include "anatomy/segment_frame.hpp"

#include <cmath>

namespace aiw {

SegmentFrame segment_frame(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& ref,
                           const glm::dvec3& fallback) {
  SegmentFrame f;
  f.origin = a;
  const glm::dvec3 d = b - a;
  f.length = glm::length(d);
  f.axis = f.length > 0 ? d / f.length : glm::normalize(fallback);
  glm::dvec3 r = ref - f.axis * glm::dot(ref, f.axis);
  if (glm::length(r) < 0.14 * glm::length(ref)) r = fallback - f.axis * glm::dot(fallback, f.axis);
  f.u = glm::normalize(r);
  f.v = glm::cross(f.axis, f.u);
  return f;
}

}  // namespace aiw
