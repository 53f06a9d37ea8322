#include "server/ingest/batch_parser.h"

#include <cmath>

#include "server/api/json_fields.h"
#include "server/auth/tokens.h"

namespace st::server::ingest {

namespace {

using api::ApiError;
using api::ErrorCode;
using api::Fields;

constexpr const char* kPalette[] = {"red", "green", "blue", "yellow", "cyan", "magenta"};

int PaletteIndex(const std::string& colour) {
  for (int i = 0; i < 6; ++i)
    if (colour == kPalette[i]) return i;
  return -1;
}

bool IsValidPortName(const std::string& port) {
  if (port.empty() || port.size() > 16) return false;
  for (char c : port)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

std::int64_t ToMicroseconds(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e6)); }

double OptionalOrNan(const Fields& f, const std::string& key, double min, double max) {
  const auto v = f.optional_number(key, min, max);
  return v ? *v : std::nan("");
}

}  // namespace

bool IsValidInstrumentCode(const std::string& code) {
  if (code.empty()) return true;
  const auto plus = code.find('+');
  if (plus == std::string::npos) return false;
  const int a = PaletteIndex(code.substr(0, plus)), b = PaletteIndex(code.substr(plus + 1));
  return a >= 0 && b >= 0 && a <= b;
}

store::IngestBatch ParseIngestBatch(const nlohmann::json& body, std::string_view raw_body, store::Id session_id,
                                    const BatchLimits& limits) {
  const Fields top(body, "", {"port", "seq", "poses", "samples"});
  store::IngestBatch batch;
  batch.session_id = session_id;
  batch.port = top.string("port", 16);
  if (!IsValidPortName(batch.port))
    throw ApiError(ErrorCode::kBadField, "/port", "letters, digits, '_' or '-' only");
  batch.seq = top.integer("seq", 0, std::int64_t{1} << 53);
  const double max_mm = limits.max_abs_mm;
  if (top.has("poses")) {
    const auto& poses = top.array("poses", limits.max_poses);
    batch.poses.reserve(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Fields f(poses[i], "/poses/" + std::to_string(i), {"t_s", "position_mm", "quaternion_wxyz", "rms_px"});
      store::TrocarPose p;
      p.t_us = ToMicroseconds(f.number("t_s", 0, limits.max_t_s));
      const auto pos = f.numbers("position_mm", 3, -max_mm, max_mm);
      const auto q = f.numbers("quaternion_wxyz", 4, -1.0, 1.0);
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      // Devices send float32 quaternions; 1e-3 allows their rounding and refuses non-rotations.
      if (std::abs(norm - 1.0) > 1e-3)
        throw ApiError(ErrorCode::kOutOfRange, f.pointer("quaternion_wxyz"), "must be a unit quaternion");
      for (int k = 0; k < 3; ++k) p.position_mm[k] = pos[k];
      for (int k = 0; k < 4; ++k) p.quaternion_wxyz[k] = q[k];
      p.rms_px = OptionalOrNan(f, "rms_px", 0, 1000);
      batch.poses.push_back(p);
    }
  }
  if (top.has("samples")) {
    const auto& samples = top.array("samples", limits.max_samples);
    batch.samples.reserve(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Fields f(samples[i], "/samples/" + std::to_string(i),
                     {"t_s", "instrument", "insertion_mm", "tilt_deg", "roll_deg", "tip_mm", "confidence"});
      analytics::InstrumentSample s;
      s.port = batch.port;
      s.t_us = ToMicroseconds(f.number("t_s", 0, limits.max_t_s));
      if (f.has("instrument")) {
        if (!samples[i]["instrument"].is_string())
          throw ApiError(ErrorCode::kBadField, f.pointer("instrument"), "expected a string");
        s.code = samples[i]["instrument"].get<std::string>();
        if (!IsValidInstrumentCode(s.code))
          throw ApiError(ErrorCode::kBadField, f.pointer("instrument"),
                         "expected \"colour0+colour1\" of the palette, lower index first, or \"\"");
      }
      s.insertion_mm = OptionalOrNan(f, "insertion_mm", -1000, 1000);
      s.tilt_deg = OptionalOrNan(f, "tilt_deg", 0, 180);
      s.roll_deg = OptionalOrNan(f, "roll_deg", -360, 360);
      if (f.has("tip_mm")) {
        const auto tip = f.numbers("tip_mm", 3, -max_mm, max_mm);
        s.tip_in_room_mm = {tip[0], tip[1], tip[2]};
      }
      s.confidence = f.number("confidence", 0, 1);
      batch.samples.push_back(std::move(s));
    }
  }
  batch.body_sha256 = auth::Sha256Hex(raw_body);
  return batch;
}

}  // namespace st::server::ingest
