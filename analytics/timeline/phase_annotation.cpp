#include "analytics/timeline/phase_annotation.h"

#include <algorithm>
#include <stdexcept>

namespace st::analytics {

std::vector<TimelineSegment> Normalise(const PhaseAnnotation& annotation, double min_gap_s) {
  if (annotation.segments.empty())
    throw std::invalid_argument("phase annotation '" + annotation.annotator + "' has no phases");
  std::vector<PhaseSegment> segs = annotation.segments;
  for (const auto& s : segs)
    if (!(s.end_s >= s.start_s))
      throw std::invalid_argument("phase '" + s.phase + "' of '" + annotation.annotator + "' ends before it starts");
  std::stable_sort(segs.begin(), segs.end(), [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
  const double first = segs.front().start_s;
  const double t0 = annotation.start_s >= 0 ? std::min(annotation.start_s, first) : first;
  const double end = std::max(annotation.end_s, segs.back().end_s);
  std::vector<TimelineSegment> out;
  if (first - t0 > min_gap_s) out.push_back({"", true, 0.0, first - t0});
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const double next = i + 1 < segs.size() ? segs[i + 1].start_s : end;
    const double e = std::min(segs[i].end_s, next);
    if (e > segs[i].start_s || i + 1 == segs.size())
      out.push_back({segs[i].phase, false, segs[i].start_s - t0, std::max(e, segs[i].start_s) - t0});
    if (next - e > min_gap_s) out.push_back({segs[i].phase, true, e - t0, next - t0});
  }
  return out;
}

double ProcedureDuration(const PhaseAnnotation& annotation) {
  const auto segs = Normalise(annotation);
  return segs.back().end_s;
}

}  // namespace st::analytics
