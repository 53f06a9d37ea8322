#include "analytics/trajectory/track.h"

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace st::analytics {

void InstrumentTrack::push(std::int64_t t, const Eigen::Vector3d& tip, double insertion, double gripper,
                           const Eigen::Vector3d& unit_axis) {
  if (!t_us.empty() && t < t_us.back())
    throw std::invalid_argument("track " + port + " " + code + ": time goes backwards at t_us=" + std::to_string(t));
  if (!tip.allFinite()) throw std::invalid_argument("track " + port + " " + code + ": tip is not finite");
  t_us.push_back(t);
  tip_mm.push_back(tip);
  insertion_mm.push_back(insertion);
  gripper_rad.push_back(gripper);
  axis.push_back(unit_axis);
}

bool EstimatePivot(const InstrumentTrack& track, Eigen::Vector3d& pivot_mm) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < track.size(); ++i)
    if (std::isfinite(track.insertion_mm[i]) && track.insertion_mm[i] > 0) rows.push_back(i);
  if (rows.size() < 8) return false;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), 4);
  Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : rows) mean += track.tip_mm[i];
  mean /= static_cast<double>(rows.size());
  // Centring on the mean tip keeps the system well scaled in room millimetres.
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Vector3d t = track.tip_mm[rows[r]] - mean;
    const double d = track.insertion_mm[rows[r]];
    const auto ri = static_cast<Eigen::Index>(r);
    a.block<1, 3>(ri, 0) = 2.0 * t.transpose();
    a(ri, 3) = -1.0;
    b[ri] = t.squaredNorm() - d * d;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector4d s = svd.singularValues();
  if (s[2] < 1e-6 * s[0]) return false;  // tips on a line: the pivot is not fixed
  if (s[3] >= 1e-6 * s[0]) {
    const Eigen::Vector4d x = svd.solve(b);
    pivot_mm = x.head<3>() + mean;
    return pivot_mm.allFinite();
  }
  // Tips in one plane (a sweep at constant height): the linear system leaves x0 + lambda n free; the
  // constraint c = |p|^2 gives two mirror solutions either side of the plane. The room frame's z points
  // down into the room (DESIGN.md), and the pivot sits above the tip, so the smaller z wins.
  const Eigen::MatrixXd& u = svd.matrixU();
  const Eigen::MatrixXd& v = svd.matrixV();
  Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
  for (int i = 0; i < 3; ++i) x0 += (u.col(i).dot(b) / s[i]) * v.col(i);
  const Eigen::Vector4d nv = v.col(3);
  const Eigen::Vector3d p0 = x0.head<3>(), np = nv.head<3>();
  const double qa = np.squaredNorm(), qb = 2 * p0.dot(np) - nv[3], qc = p0.squaredNorm() - x0[3];
  const double disc = qb * qb - 4 * qa * qc;
  if (!(qa > 0) || disc < 0) return false;
  const double l1 = (-qb + std::sqrt(disc)) / (2 * qa), l2 = (-qb - std::sqrt(disc)) / (2 * qa);
  const Eigen::Vector3d c1 = p0 + l1 * np, c2 = p0 + l2 * np;
  pivot_mm = (c1.z() < c2.z() ? c1 : c2) + mean;
  return pivot_mm.allFinite();
}

std::vector<InstrumentTrack> TracksFromSamples(const std::vector<InstrumentSample>& samples) {
  std::vector<InstrumentTrack> tracks;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::map<std::string, std::int64_t> last_t_by_port;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const InstrumentSample& s = samples[i];
    auto [last, fresh] = last_t_by_port.emplace(s.port, s.t_us);
    if (!fresh) {
      if (s.t_us < last->second)
        throw std::invalid_argument("sample " + std::to_string(i) + ": time goes backwards for port " + s.port + " (" +
                                    std::to_string(s.t_us) + " us after " + std::to_string(last->second) + " us)");
      last->second = s.t_us;
    }
    if (!s.present() || !s.has_tip()) continue;
    auto [it, inserted] = index.emplace(std::make_pair(s.port, s.code), tracks.size());
    if (inserted) {
      tracks.emplace_back();
      tracks.back().port = s.port;
      tracks.back().code = s.code;
      tracks.back().instrument = s.instrument;
    }
    tracks[it->second].push(s.t_us, s.tip_in_room_mm, s.insertion_mm, s.gripper_rad);
  }
  for (InstrumentTrack& track : tracks) {
    Eigen::Vector3d pivot;
    if (!EstimatePivot(track, pivot)) continue;
    for (std::size_t i = 0; i < track.size(); ++i) {
      const Eigen::Vector3d d = pivot - track.tip_mm[i];
      if (d.norm() > 1e-6) track.axis[i] = d.normalized();
    }
  }
  return tracks;
}

}  // namespace st::analytics
