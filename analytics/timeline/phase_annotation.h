// Annotated phase timelines: what a phase table (Cholec80 CSV, ANVIL) says about one procedure.
// One procedure may carry several annotations (several annotators); models learn from all of them and
// evaluations leave a procedure out with all of its annotations.
// Thread-safety: plain values.
#pragma once
#include <string>
#include <vector>

namespace st::analytics {

struct PhaseSegment {
  std::string phase;
  double start_s = 0.0;  // since the video start
  double end_s = 0.0;
};

struct PhaseAnnotation {
  std::string annotator;               // file or column it came from, for messages
  std::vector<PhaseSegment> segments;  // any order as read; Normalise() sorts them
  double end_s = 0.0;                  // procedure end: the video length when known, else the last phase end
  // Procedure start since the video start; negative (the default) = the first phase start. 0 takes the
  // video start as the procedure start, with the time before the first phase a lead-in (below).
  double start_s = -1.0;
};

struct AnnotatedProcedure {
  std::string id;
  std::vector<PhaseAnnotation> annotations;
};

// One step of an annotated timeline after normalisation: a phase being worked on, or the gap after it
// (annotators leave time between phases unlabelled; POEM does so for minutes).
struct TimelineSegment {
  std::string phase;
  // true: the unlabelled time after `phase` ended and before the next phase started; with an empty
  // `phase`, the lead-in from the procedure start to the first phase (PhaseAnnotation::start_s).
  bool gap = false;
  double start_s = 0.0;  // since the procedure start (the first phase start unless start_s says otherwise)
  double end_s = 0.0;
};

// Sorts segments by start, clips each at the next one's start (annotators overlap by a frame or two),
// inserts gaps longer than min_gap_s, and measures time from the procedure start. The procedure is taken
// to run from annotation.start_s (by default the first phase start, the first instrument in) to
// annotation.end_s; a lead-in longer than min_gap_s before the first phase becomes the first segment.
// Throws std::invalid_argument for an annotation without segments or with end before start.
std::vector<TimelineSegment> Normalise(const PhaseAnnotation& annotation, double min_gap_s = 1.0);
double ProcedureDuration(const PhaseAnnotation& annotation);  // end_s - first phase start

}  // namespace st::analytics
