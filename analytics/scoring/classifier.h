// Skill classifiers on standardised metric vectors, with the cross-validated choice between them.
//   LDA: shared covariance S_w (pooled within-class), shrunk S = (1 - g) S_w + g (tr S_w / D) I;
//        score_c(z) = mu_c' S^-1 z - mu_c' S^-1 mu_c / 2 + ln pi_c; probabilities = softmax(score).
//   Logistic: multinomial softmax(W z + b), minimising mean cross-entropy + (lambda/2) |W|^2 by Newton.
//   kNN: the k nearest training vectors (Euclidean) vote; probabilities are Laplace-smoothed vote shares
//        (votes + 1) / (k + classes seen).
// Feature subset: with top_features > 0 the model keeps the top_features inputs of highest one-way ANOVA F
// between the training classes (F = between-class variance / within-class variance) and ignores the rest;
// ranking happens inside FitModel, so cross-validation scores the selection honestly.
// Classes are 0..classes-1; a class absent from training gets probability 0.
// Thread-safety: a Model is immutable after fitting; its const methods may be called from any thread.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace st::analytics {

enum class ModelKind { kLda, kLogistic, kKnn };

struct ModelSpec {
  ModelKind kind = ModelKind::kLda;
  double parameter = 0.5;  // LDA shrinkage g in [0, 1]; logistic lambda > 0; kNN k >= 1
  int top_features = 0;    // 0 = all inputs
  std::string name() const;  // "lda(0.5)", "logistic(0.1)/top8", "knn(3)"
};

struct Model {
  ModelSpec spec;
  int classes = 0;
  std::vector<Eigen::Index> selected;  // inputs used, in order (all when no subset was asked for)
  Eigen::MatrixXd weights;  // linear models: classes x D
  Eigen::VectorXd bias;     // linear models: classes (-inf for absent classes)
  Eigen::MatrixXd train_z;  // kNN: N x D
  std::vector<int> train_y; // kNN

  Eigen::VectorXd probabilities(const Eigen::VectorXd& z) const;
  int predict(const Eigen::VectorXd& z) const;
};

// Fits a model; throws std::invalid_argument for empty data, mismatched sizes or a label out of range.
Model FitModel(const ModelSpec& spec, const Eigen::MatrixXd& z, const std::vector<int>& y, int classes);

// One-way ANOVA F of each column of z between the classes of y (0 for a column without within-class spread).
Eigen::VectorXd AnovaF(const Eigen::MatrixXd& z, const std::vector<int>& y, int classes);

struct CandidateScore {
  ModelSpec spec;
  double accuracy = 0;        // cross-validated
  double mean_log_prob = 0;   // of the true class, probabilities floored at 1e-6
};

// The default candidate grid: LDA g in {0.2, 0.5, 0.8}, logistic lambda in {0.01, 0.1, 1}, kNN k in {1, 3, 5},
// each on all inputs and on the top 4 and top 8 by F.
std::vector<ModelSpec> DefaultCandidates();

// Cross-validates each candidate: leave-one-group-out when groups has at least 2 distinct values, else
// leave-one-out. Standardisation is refitted inside every fold. Returns the scores in candidate order.
std::vector<CandidateScore> CrossValidate(const std::vector<ModelSpec>& candidates, const Eigen::MatrixXd& x,
                                          const std::vector<int>& y, const std::vector<int>& groups, int classes);

// The best of the scores: highest accuracy, then highest mean log-probability, then earliest.
std::size_t BestCandidate(const std::vector<CandidateScore>& scores);

}  // namespace st::analytics
