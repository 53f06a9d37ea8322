// The unary part detector: a random forest (cv::ml::RTrees) over the HOG features of 50x50 patches that
// labels a patch centre as background, jaw tip, joint or shaft, with the probability of each class the
// share of trees voting for it (the paper's Phi_conf = 1/T sum_t pi_t(x)). After training the trees are
// copied into flat arrays and walked directly on a HogField, reading only the features on each path; a
// test checks the votes against RTrees::getVotes.
//
// One tip class serves both jaws: a left and a right tip differ only by where the other jaw lies, which
// the CRF decides from geometry; the forest therefore needs n parts - 1 + 1 classes, not n + 1.
// Thread-safety: a PartForest is immutable after construction; Probabilities() is const.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "vision/forceps/hog_field.h"

namespace st::vision {

enum class PartClass : int { kBackground = 0, kTip = 1, kJoint = 2, kShaft = 3 };
constexpr int kPartClasses = 4;
using PartProbabilities = std::array<float, kPartClasses>;

struct PartForestOptions {
  // Trees: the paper used 50; 32 keeps the probability steps at 3 % and the per-frame cost low.
  int trees = 32;
  // Depth limit: the paper used 25; with a few thousand patches trees stop growing well before 16.
  int max_depth = 16;
  // Smallest node split, samples: smaller overfits the renderer's noise.
  int min_sample_count = 4;
  std::string Check() const;
};

class PartForest {
 public:
  // samples: N x 576 CV_32F HOG rows; labels: N x 1 CV_32S PartClass values, every class present.
  // Deterministic: cv::ml::RTrees seeds its own generator. Throws std::invalid_argument on bad input.
  PartForest(const cv::Mat& samples, const cv::Mat& labels, const PartForestOptions& options);

  PartProbabilities Probabilities(const HogField& field, int i, int j) const;
  PartProbabilities Probabilities(const float* features) const;
  // The same votes through OpenCV, for the test that the flat copy walks the trees as OpenCV does.
  PartProbabilities OpenCvProbabilities(const float* features) const;
  int trees() const { return static_cast<int>(roots_.size()); }

 private:
  struct Node {
    std::int32_t feature;  // -1 at a leaf
    float threshold;       // go left when value <= threshold (swapped when the split is inversed)
    std::int32_t left, right;
    std::int32_t leaf_class;
  };
  template <typename Read>
  PartProbabilities Walk(Read read) const;
  std::vector<Node> nodes_;
  std::vector<std::int32_t> roots_;
  cv::Ptr<cv::ml::RTrees> rtrees_;
};

}  // namespace st::vision
