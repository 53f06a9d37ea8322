#include "vision/forceps/part_forest.h"

#include <stdexcept>

namespace st::vision {

std::string PartForestOptions::Check() const {
  if (trees < 1 || trees > 500) return "trees must be in [1, 500]";
  if (max_depth < 2 || max_depth > 40) return "max_depth must be in [2, 40]";
  if (min_sample_count < 1) return "min_sample_count must be at least 1";
  return "";
}

PartForest::PartForest(const cv::Mat& samples, const cv::Mat& labels, const PartForestOptions& options) {
  if (auto e = options.Check(); !e.empty()) throw std::invalid_argument("part forest: " + e);
  if (samples.type() != CV_32F || samples.cols != HogField::kFeatures || samples.rows < kPartClasses)
    throw std::invalid_argument("part forest: samples must be N x 576 CV_32F");
  if (labels.type() != CV_32S || labels.rows != samples.rows || labels.cols != 1)
    throw std::invalid_argument("part forest: labels must be N x 1 CV_32S, one per sample");
  bool present[kPartClasses] = {};
  for (int r = 0; r < labels.rows; ++r) {
    const int c = labels.at<int>(r);
    if (c < 0 || c >= kPartClasses) throw std::invalid_argument("part forest: label " + std::to_string(c) + " is not a part class");
    present[c] = true;
  }
  for (bool p : present)
    if (!p) throw std::invalid_argument("part forest: every part class needs training samples");
  rtrees_ = cv::ml::RTrees::create();
  rtrees_->setMaxDepth(options.max_depth);
  rtrees_->setMinSampleCount(options.min_sample_count);
  rtrees_->setMaxCategories(kPartClasses);
  rtrees_->setCalculateVarImportance(false);
  rtrees_->setActiveVarCount(0);  // sqrt(576) = 24 features tried per split
  rtrees_->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options.trees, 0));
  cv::Mat var_type(HogField::kFeatures + 1, 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  var_type.at<uchar>(HogField::kFeatures) = cv::ml::VAR_CATEGORICAL;
  rtrees_->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels, cv::noArray(), cv::noArray(), cv::noArray(), var_type));
  const auto& nodes = rtrees_->getNodes();
  const auto& splits = rtrees_->getSplits();
  nodes_.reserve(nodes.size());
  for (const auto& n : nodes) {
    Node out{-1, 0.0f, -1, -1, n.classIdx};
    if (n.split >= 0) {
      const auto& s = splits[static_cast<size_t>(n.split)];
      out.feature = s.varIdx;
      out.threshold = s.c;
      out.left = s.inversed ? n.right : n.left;
      out.right = s.inversed ? n.left : n.right;
    }
    nodes_.push_back(out);
  }
  roots_.assign(rtrees_->getRoots().begin(), rtrees_->getRoots().end());
}

template <typename Read>
PartProbabilities PartForest::Walk(Read read) const {
  PartProbabilities p{};
  for (const std::int32_t root : roots_) {
    const Node* n = &nodes_[static_cast<size_t>(root)];
    while (n->feature >= 0) n = &nodes_[static_cast<size_t>(read(n->feature) <= n->threshold ? n->left : n->right)];
    p[static_cast<size_t>(n->leaf_class)] += 1.0f;
  }
  const float inv = 1.0f / static_cast<float>(roots_.size());
  for (float& v : p) v *= inv;
  return p;
}

PartProbabilities PartForest::Probabilities(const HogField& field, int i, int j) const {
  return Walk([&](int f) { return field.feature(i, j, f); });
}

PartProbabilities PartForest::Probabilities(const float* features) const {
  return Walk([&](int f) { return features[f]; });
}

PartProbabilities PartForest::OpenCvProbabilities(const float* features) const {
  cv::Mat sample(1, HogField::kFeatures, CV_32F, const_cast<float*>(features)), votes;
  rtrees_->getVotes(sample, votes, 0);
  // Row 0 holds the class labels, row 1 the vote counts.
  PartProbabilities p{};
  for (int c = 0; c < votes.cols; ++c) p[static_cast<size_t>(votes.at<int>(0, c))] = static_cast<float>(votes.at<int>(1, c)) / static_cast<float>(roots_.size());
  return p;
}

}  // namespace st::vision
