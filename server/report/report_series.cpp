#include "server/report/report_series.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analytics/trajectory/track.h"
#include "analytics/trajectory/trajectory.h"

namespace st::server::report {

namespace {

// Min and max of each bucket, in time order: a plot at a few hundred pixels then shows the same envelope
// as the full series.
std::vector<PlotPoint> Envelope(const std::vector<PlotPoint>& in, std::size_t max_points) {
  if (in.size() <= max_points) return in;
  const std::size_t buckets = std::max<std::size_t>(1, max_points / 2);
  std::vector<PlotPoint> out;
  out.reserve(2 * buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * in.size() / buckets, hi = (b + 1) * in.size() / buckets;
    if (lo >= hi) continue;
    auto [mn, mx] = std::minmax_element(in.begin() + static_cast<long>(lo), in.begin() + static_cast<long>(hi),
                                        [](const PlotPoint& a, const PlotPoint& b) { return a.y < b.y; });
    if (mn > mx) std::swap(mn, mx);
    out.push_back(*mn);
    if (mx != mn) out.push_back(*mx);
  }
  return out;
}

std::vector<PlotPoint> Stride(const std::vector<PlotPoint>& in, std::size_t max_points) {
  if (in.size() <= max_points) return in;
  std::vector<PlotPoint> out;
  const std::size_t step = (in.size() + max_points - 1) / max_points;
  for (std::size_t i = 0; i < in.size(); i += step) out.push_back(in[i]);
  if (out.empty() || (in.size() - 1) % step != 0) out.push_back(in.back());
  return out;
}

}  // namespace

ReportSeries BuildReportSeries(const std::vector<analytics::InstrumentSample>& samples, int max_points) {
  if (max_points < 16) throw std::invalid_argument("max_points must be at least 16, got " + std::to_string(max_points));
  ReportSeries out;
  const analytics::TrajectoryOptions options;
  bool any = false;
  for (const auto& track : analytics::TracksFromSamples(samples)) {
    const analytics::Trajectory trajectory = analytics::BuildTrajectory(track, options);
    if (trajectory.segments.empty()) continue;
    InstrumentSeries s{track.port, track.code, track.instrument, {}, {}, 0.0};
    std::size_t total = 0;
    for (const auto& seg : trajectory.segments) total += static_cast<std::size_t>(seg.size());
    for (const auto& seg : trajectory.segments) {
      const Eigen::Index n = seg.size();
      if (n < 2) continue;
      // Each piece gets its share of the point budget.
      const std::size_t budget =
          std::max<std::size_t>(8, static_cast<std::size_t>(max_points) * static_cast<std::size_t>(n) / std::max<std::size_t>(total, 1));
      std::vector<PlotPoint> speed, path;
      speed.reserve(static_cast<std::size_t>(n));
      path.reserve(static_cast<std::size_t>(n));
      for (Eigen::Index k = 0; k < n; ++k) {
        const double t_s = static_cast<double>(seg.t0_us) * 1e-6 + static_cast<double>(k) / trajectory.rate_hz;
        // Central differences inside, one-sided at the ends, as a plot of the smoothed path's speed.
        const Eigen::Index a = std::max<Eigen::Index>(0, k - 1), b = std::min<Eigen::Index>(n - 1, k + 1);
        const double v = (seg.tip_mm.col(b) - seg.tip_mm.col(a)).norm() * trajectory.rate_hz / static_cast<double>(b - a);
        speed.push_back({t_s, v});
        path.push_back({seg.tip_mm(0, k), seg.tip_mm(1, k)});
        s.peak_speed_mm_s = std::max(s.peak_speed_mm_s, v);
        if (!any) out.t0_s = out.t1_s = t_s, any = true;
        out.t0_s = std::min(out.t0_s, t_s);
        out.t1_s = std::max(out.t1_s, t_s);
      }
      s.speed_mm_s.push_back(Envelope(speed, budget));
      s.path_xy_mm.push_back(Stride(path, budget));
    }
    if (!s.speed_mm_s.empty()) out.instruments.push_back(std::move(s));
  }
  return out;
}

}  // namespace st::server::report
