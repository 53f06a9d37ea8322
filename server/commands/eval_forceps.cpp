// smart-trocar eval forceps: the forceps issue's figures on rendered laparoscope sequences with ground
// truth (vision/forceps/forceps_scenes.h): jaws opening and closing, motion, roll, the instrument leaving
// the view and returning. The part forest and priors are trained at start-up on separate random frames of
// a different tissue (fixed seeds).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "analytics/stats/summary.h"
#include "server/cli/args.h"
#include "server/cli/registry.h"
#include "server/commands/forceps_training_args.h"
#include "vision/forceps/forceps_drawing.h"
#include "vision/forceps/forceps_evaluation.h"
#include "vision/forceps/forceps_tip_evidence.h"

namespace {

double TruthImageOpening(const st::vision::ForcepsTruth& t) {
  const Eigen::Vector2d a = st::vision::PartAngles({t.left_tip_px, t.right_tip_px, t.joint_px, t.shaft_point_px});
  return std::abs(a[1] - a[0]);
}

// The tip evidence of one jaw-length group (see forceps_tip_evidence.h).
nlohmann::json EvidenceJson(const st::vision::TipEvidenceFigures::Group& g) {
  const double n = std::max(1, g.tips);
  if (g.probability.empty()) return {{"tips", 0}};
  return {{"tips", g.tips}, {"hypothesis_within_10px", g.within_10px / n}, {"hypothesis_within_5px", g.within_5px / n},
          {"tip_probability_median", st::analytics::Median(g.probability)}, {"tip_probability_p10", st::analytics::Percentile(g.probability, 10.0)}};
}

// Distance from `to` to the nearest tip hypothesis, px (1e9 without any).
double Nearest(const std::vector<Eigen::Vector2d>& hypotheses, const Eigen::Vector2d& to) {
  double best = 1e9;
  for (const auto& h : hypotheses) best = std::min(best, (h - to).norm());
  return best;
}

int EvalForceps(const std::vector<std::string>& argv) {
  st::cli::Args args("smart-trocar eval forceps [--sequences N] [--frames N] [--train-frames N] [--seed S] [--draw DIR]",
                     "Tips, strict PCP, jaw opening, re-acquisition and speed of the CRF forceps tracker on rendered\n"
                     "640x480 laparoscope sequences, and prints JSON. --draw writes every 40th frame with the parts drawn.");
  args.option("sequences", "N", "sequences", "4").option("frames", "N", "frames per sequence (30 Hz)", "240")
      .option("train-frames", "N", "rendered training frames", "120").option("seed", "S", "sequence seed", "1")
      .option("draw", "DIR", "write annotated PNGs here").option("draw-every", "N", "draw every Nth frame", "40")
      .option("appearance", "A", "the sequences' instrument: toy, maryland or random (one drawn per sequence)", "toy")
      .option("max-red-minus-green", "L", "colour gate of the part hypotheses, 8-bit levels (<= 0 off; see part_candidates.h)", "28")
      .flag("per-frame", "print one line per frame to stderr (errors, region, confidence)");
  st::cli::AddForcepsTrainingOptions(args);
  args.parse(argv);
  const int sequences = static_cast<int>(args.get_int("sequences")), frames = static_cast<int>(args.get_int("frames"));
  if (sequences < 1 || frames < 60) throw st::cli::UsageError("--sequences must be >= 1 and --frames >= 60");
  const auto draw = args.get_optional("draw");
  const int draw_every = std::max(1, static_cast<int>(args.get_int("draw-every")));
  const bool per_frame = args.is_set("per-frame");
  if (draw) std::filesystem::create_directories(*draw);
  cv::setNumThreads(1);
  st::vision::ForcepsTrainingOptions training = st::cli::ForcepsTrainingFromArgs(args);
  training.frames = static_cast<int>(args.get_int("train-frames"));
  const double t0 = st::vision::ThreadCpuMs();
  auto model = std::make_shared<const st::vision::ForcepsModel>(st::vision::TrainForcepsModel(training));
  const double train_ms = st::vision::ThreadCpuMs() - t0;
  st::vision::ForcepsTrackerOptions options;
  options.camera = st::vision::ForcepsCamera();
  options.colour_gate.max_red_minus_green = args.get_double("max-red-minus-green");
  st::vision::ForcepsSequenceFigures all;
  st::vision::TipEvidenceFigures evidence;
  nlohmann::json per_sequence = nlohmann::json::array();
  const auto seed = static_cast<std::uint64_t>(args.get_int("seed"));
  for (int s = 0; s < sequences; ++s) {
    const st::vision::LaparoscopeRenderer renderer(options.camera, st::vision::ForcepsTissue(seed * 100 + static_cast<std::uint64_t>(s) + 7));
    const std::uint64_t sequence_seed = seed * 100 + static_cast<std::uint64_t>(s);
    const auto seq = st::vision::ForcepsSequence(sequence_seed, options.camera, frames, frames / 2,
                                                 st::vision::ForcepsAppearance(args.get("appearance"), sequence_seed));
    // The tracker knows the instrument's geometry, as the catalogue tells the service.
    st::vision::SetForcepsInstrument(options, st::vision::InstrumentGeometryOf(seq.front().spec.instruments.front()));
    st::vision::ForcepsTracker tracker(model, options);
    const auto fig = st::vision::RunForcepsSequence(renderer, seq, tracker, [&](int f, const st::vision::LaparoscopeFrame& frame,
                                                                               const st::vision::ForcepsPose& pose, const st::vision::ForcepsFrameScore& score) {
      st::vision::TipEvidence tip_evidence;
      if (score.scored && !seq[static_cast<size_t>(f)].away) {
        const cv::Mat grey = st::vision::InstrumentChannel(frame.image, model->channel);
        tip_evidence = st::vision::MeasureTipEvidence(grey, seq[static_cast<size_t>(f)].truth, *model->forest, pose.tip_hypotheses);
        evidence.Add(tip_evidence);
      }
      if (per_frame)
        std::cerr << "seq " << s << " frame " << f << (pose.status == st::vision::ForcepsStatus::kOk ? " ok" : " lost") << (pose.full_frame ? " full" : " roi") << (pose.axis_from_edges ? " axis" : " noaxis")
                  << " L " << score.left_error_px << " R " << score.right_error_px << " C " << score.joint_error_px << " open "
                  << pose.opening_rad * 57.2958 << "/" << seq[static_cast<size_t>(f)].truth.opening_rad * 57.2958 << " img " << pose.image_opening_rad * 57.2958
                  << " conf " << pose.confidence << " truthimg " << TruthImageOpening(seq[static_cast<size_t>(f)].truth) * 57.2958
                  << " jawpx " << (seq[static_cast<size_t>(f)].truth.left_tip_px - seq[static_cast<size_t>(f)].truth.joint_px).norm() << "/"
                  << (seq[static_cast<size_t>(f)].truth.right_tip_px - seq[static_cast<size_t>(f)].truth.joint_px).norm() << " hypL "
                  << Nearest(pose.tip_hypotheses, seq[static_cast<size_t>(f)].truth.left_tip_px) << " hypR "
                  << Nearest(pose.tip_hypotheses, seq[static_cast<size_t>(f)].truth.right_tip_px) << " hypC "
                  << Nearest(pose.joint_hypotheses, seq[static_cast<size_t>(f)].truth.joint_px) << " pL " << tip_evidence.tip_probability[0]
                  << " pR " << tip_evidence.tip_probability[1] << " truthLRC " << seq[static_cast<size_t>(f)].truth.left_tip_px.transpose() << " "
                  << seq[static_cast<size_t>(f)].truth.right_tip_px.transpose() << " " << seq[static_cast<size_t>(f)].truth.joint_px.transpose() << " poseLRC "
                  << pose.parts.left.transpose() << " " << pose.parts.right.transpose() << " " << pose.parts.joint.transpose() << (score.scored && !seq[static_cast<size_t>(f)].away ? " scored" : "") << "\n";
      if (!draw || f % draw_every != 0) return;
      cv::Mat out = frame.image.clone();
      st::vision::DrawForcepsPose(out, pose, &seq[static_cast<size_t>(f)].truth);
      cv::imwrite(*draw + "/forceps_s" + std::to_string(s) + "_f" + std::to_string(f) + ".png", out);
    });
    per_sequence.push_back({{"scored", fig.scored}, {"both_tips_within_10px", fig.scored ? double(fig.both_tips_within) / fig.scored : 0.0},
                            {"reacquisition_frames_both_tips_within_10px", fig.reacquisition_frames},
                            {"reacquisition_frames_joint_found", fig.reacquisition_joint_frames}});
    all.Add(fig);
  }
  namespace sa = st::analytics;
  const double total_ms = [&] { double t = 0; for (double m : all.ms_per_frame) t += m; return t; }();
  nlohmann::json out = {
      {"frames", all.frames},
      {"scored_frames", all.scored},
      {"found_share", all.scored ? double(all.found) / all.scored : 0.0},
      {"both_tips_within_10px_share", all.scored ? double(all.both_tips_within) / all.scored : 0.0},
      {"strict_pcp_alpha_0_5", all.scored ? double(all.pcp_correct) / (2.0 * all.scored) : 0.0},
      {"worse_tip_error_median_px", sa::Median(all.tip_error_px)},
      {"jaw_opening_error_median_deg", sa::Median(all.opening_error_deg)},
      {"jaw_opening_error_p90_deg", sa::Percentile(all.opening_error_deg, 90.0)},
      {"shaft_angle_error_median_deg", sa::Median(all.shaft_angle_error_deg)},
      {"reacquisition_frames_both_tips_within_10px", all.reacquisition_frames},
      {"reacquisition_frames_joint_found", all.reacquisition_joint_frames},
      {"withdrawn_frames", all.withdrawn_frames},
      {"withdrawn_reported_lost_share", all.withdrawn_frames ? double(all.withdrawn_reported_lost) / all.withdrawn_frames : 0.0},
      {"ms_per_frame_median", sa::Median(all.ms_per_frame)},
      {"ms_per_frame_p95", sa::Percentile(all.ms_per_frame, 95.0)},
      {"fps_single_thread", all.frames / (total_ms * 1e-3)},
      {"training_ms", train_ms},
      {"training_patches", model->training_patches},
      {"priors", {{"log_ratio_mean", model->priors.log_ratio_mean}, {"log_ratio_sigma", model->priors.log_ratio_sigma},
                  {"closed_weight", model->priors.closed.weight}, {"closed_mean_rad", {model->priors.closed.mean.x(), model->priors.closed.mean.y()}},
                  {"open_mean_rad", {model->priors.open.mean.x(), model->priors.open.mean.y()}}}},
      {"tip_evidence", {{"short_jaw_px", evidence.short_jaw_px}, {"short_jaws", EvidenceJson(evidence.short_jaws)},
                        {"long_jaws", EvidenceJson(evidence.long_jaws)}}},
      {"sequences", per_sequence}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

const st::cli::RegisterCommand kEvalForceps("eval", "forceps", "CRF forceps pose on rendered laparoscope sequences", EvalForceps);

}  // namespace
