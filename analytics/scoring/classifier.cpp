#include "analytics/scoring/classifier.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "analytics/scoring/standardizer.h"

namespace st::analytics {

namespace {

Eigen::VectorXd Softmax(const Eigen::VectorXd& s) {
  const double m = s.maxCoeff();
  Eigen::VectorXd e = (s.array() - m).exp().matrix();
  for (Eigen::Index c = 0; c < s.size(); ++c)
    if (!std::isfinite(s[c])) e[c] = 0;  // absent classes
  return e / e.sum();
}

std::vector<int> PresentClasses(const std::vector<int>& y, int classes) {
  std::vector<int> present;
  for (int c = 0; c < classes; ++c)
    if (std::find(y.begin(), y.end(), c) != y.end()) present.push_back(c);
  return present;
}

void FitLda(Model& m, const Eigen::MatrixXd& z, const std::vector<int>& y) {
  const Eigen::Index d = z.cols();
  const auto n = static_cast<double>(z.rows());
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(m.classes, d);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(m.classes);
  for (Eigen::Index i = 0; i < z.rows(); ++i) means.row(y[static_cast<std::size_t>(i)]) += z.row(i), counts[y[static_cast<std::size_t>(i)]] += 1;
  Eigen::MatrixXd within = Eigen::MatrixXd::Zero(d, d);
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    const int c = y[static_cast<std::size_t>(i)];
    const Eigen::VectorXd r = z.row(i).transpose() - means.row(c).transpose() / counts[c];
    within += r * r.transpose();
  }
  const double present = static_cast<double>((counts.array() > 0).count());
  within /= std::max(1.0, n - present);
  const double g = m.spec.parameter;
  const double avg_var = within.trace() / static_cast<double>(d);
  const Eigen::MatrixXd shrunk = (1 - g) * within + g * std::max(avg_var, 1e-6) * Eigen::MatrixXd::Identity(d, d);
  const Eigen::LDLT<Eigen::MatrixXd> solver(shrunk);
  m.weights = Eigen::MatrixXd::Zero(m.classes, d);
  m.bias = Eigen::VectorXd::Constant(m.classes, -std::numeric_limits<double>::infinity());
  for (int c = 0; c < m.classes; ++c) {
    if (counts[c] == 0) continue;
    const Eigen::VectorXd mu = means.row(c).transpose() / counts[c];
    const Eigen::VectorXd w = solver.solve(mu);
    m.weights.row(c) = w.transpose();
    m.bias[c] = -0.5 * mu.dot(w) + std::log(counts[c] / n);
  }
}

void FitLogistic(Model& m, const Eigen::MatrixXd& z, const std::vector<int>& y) {
  const std::vector<int> present = PresentClasses(y, m.classes);
  const Eigen::Index d = z.cols(), da = d + 1, n = z.rows();
  const auto k = static_cast<Eigen::Index>(present.size());
  const double lambda = m.spec.parameter, dn = static_cast<double>(n);
  Eigen::MatrixXd xa(n, da);
  xa << z, Eigen::VectorXd::Ones(n);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(k * da);
  auto loss = [&](const Eigen::VectorXd& th, Eigen::MatrixXd* probs) {
    double l = 0;
    Eigen::MatrixXd p(n, k);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::VectorXd s(k);
      for (Eigen::Index c = 0; c < k; ++c) s[c] = xa.row(i).dot(th.segment(c * da, da));
      p.row(i) = Softmax(s).transpose();
      const auto yi = std::find(present.begin(), present.end(), y[static_cast<std::size_t>(i)]) - present.begin();
      l -= std::log(std::max(p(i, yi), 1e-300));
    }
    l /= dn;
    for (Eigen::Index c = 0; c < k; ++c) l += 0.5 * lambda * th.segment(c * da, d).squaredNorm();
    if (probs) *probs = p;
    return l;
  };
  Eigen::MatrixXd p;
  double current = loss(theta, &p);
  for (int iter = 0; iter < 50 && k > 1; ++iter) {
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(k * da);
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(k * da, k * da);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto yi = std::find(present.begin(), present.end(), y[static_cast<std::size_t>(i)]) - present.begin();
      const Eigen::MatrixXd xx = xa.row(i).transpose() * xa.row(i);
      for (Eigen::Index c = 0; c < k; ++c) {
        grad.segment(c * da, da) += (p(i, c) - (c == yi ? 1.0 : 0.0)) * xa.row(i).transpose() / dn;
        for (Eigen::Index c2 = 0; c2 < k; ++c2)
          hess.block(c * da, c2 * da, da, da) += p(i, c) * ((c == c2 ? 1.0 : 0.0) - p(i, c2)) * xx / dn;
      }
    }
    for (Eigen::Index c = 0; c < k; ++c) {
      grad.segment(c * da, d) += lambda * theta.segment(c * da, d);
      hess.block(c * da, c * da, d, d) += lambda * Eigen::MatrixXd::Identity(d, d);
      hess(c * da + d, c * da + d) += 1e-8;  // the softmax's shift freedom in the biases
    }
    const Eigen::VectorXd step = hess.ldlt().solve(grad);
    double t = 1;
    bool improved = false;
    for (int h = 0; h < 30; ++h, t /= 2) {
      const Eigen::VectorXd next = theta - t * step;
      Eigen::MatrixXd pn;
      const double l = loss(next, &pn);
      if (l < current) {
        improved = current - l > 1e-12;
        theta = next, current = l, p = pn;
        break;
      }
    }
    if (!improved) break;
  }
  m.weights = Eigen::MatrixXd::Zero(m.classes, d);
  m.bias = Eigen::VectorXd::Constant(m.classes, -std::numeric_limits<double>::infinity());
  for (Eigen::Index c = 0; c < k; ++c) {
    m.weights.row(present[static_cast<std::size_t>(c)]) = theta.segment(c * da, d).transpose();
    m.bias[present[static_cast<std::size_t>(c)]] = theta[c * da + d];
  }
}

}  // namespace

std::string ModelSpec::name() const {
  std::ostringstream s;
  s << (kind == ModelKind::kLda ? "lda" : kind == ModelKind::kLogistic ? "logistic" : "knn") << "(" << parameter << ")";
  if (top_features > 0) s << "/top" << top_features;
  return s.str();
}

Eigen::VectorXd Model::probabilities(const Eigen::VectorXd& full) const {
  Eigen::VectorXd z(static_cast<Eigen::Index>(selected.size()));
  for (std::size_t j = 0; j < selected.size(); ++j) {
    if (selected[j] >= full.size()) throw std::invalid_argument("classifier: input vector is too short");
    z[static_cast<Eigen::Index>(j)] = full[selected[j]];
  }
  if (spec.kind != ModelKind::kKnn) return Softmax(weights * z + bias);
  std::vector<std::pair<double, int>> d;
  for (Eigen::Index i = 0; i < train_z.rows(); ++i) d.emplace_back((train_z.row(i).transpose() - z).squaredNorm(), train_y[static_cast<std::size_t>(i)]);
  const auto k = std::min<std::size_t>(d.size(), static_cast<std::size_t>(std::max(1.0, spec.parameter)));
  std::partial_sort(d.begin(), d.begin() + static_cast<long>(k), d.end());
  // Laplace-smoothed vote shares over the classes seen in training: one neighbour is evidence, not
  // certainty. Ties between classes are broken towards the nearer neighbours by a tiny rank weight.
  Eigen::VectorXd votes = Eigen::VectorXd::Zero(classes);
  for (int label : train_y) votes[label] = 1.0;
  for (std::size_t i = 0; i < k; ++i) votes[d[i].second] += 1.0 + 1e-6 * static_cast<double>(k - i);
  return votes / votes.sum();
}

int Model::predict(const Eigen::VectorXd& z) const {
  Eigen::Index best = 0;
  probabilities(z).maxCoeff(&best);
  return static_cast<int>(best);
}

Eigen::VectorXd AnovaF(const Eigen::MatrixXd& z, const std::vector<int>& y, int classes) {
  const Eigen::Index n = z.rows(), d = z.cols();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(classes);
  for (int label : y) counts[label] += 1;
  const double present = static_cast<double>((counts.array() > 0).count());
  if (present < 2 || static_cast<double>(n) <= present) return f;
  for (Eigen::Index j = 0; j < d; ++j) {
    Eigen::VectorXd sums = Eigen::VectorXd::Zero(classes);
    for (Eigen::Index i = 0; i < n; ++i) sums[y[static_cast<std::size_t>(i)]] += z(i, j);
    const double mean = z.col(j).mean();
    double between = 0, within = 0;
    for (int c = 0; c < classes; ++c)
      if (counts[c] > 0) between += counts[c] * std::pow(sums[c] / counts[c] - mean, 2);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int c = y[static_cast<std::size_t>(i)];
      within += std::pow(z(i, j) - sums[c] / counts[c], 2);
    }
    between /= present - 1;
    within /= static_cast<double>(n) - present;
    f[j] = within > 0 ? between / within : 0.0;
  }
  return f;
}

Model FitModel(const ModelSpec& spec, const Eigen::MatrixXd& z_all, const std::vector<int>& y, int classes) {
  const Eigen::MatrixXd& z0 = z_all;
  if (z0.rows() == 0) throw std::invalid_argument("classifier: no training vectors");
  if (static_cast<std::size_t>(z0.rows()) != y.size()) throw std::invalid_argument("classifier: labels and vectors differ in count");
  for (int label : y)
    if (label < 0 || label >= classes) throw std::invalid_argument("classifier: label " + std::to_string(label) + " out of range");
  Model m;
  m.spec = spec;
  m.classes = classes;
  const Eigen::Index d = z0.cols();
  if (spec.top_features > 0 && spec.top_features < d) {
    const Eigen::VectorXd f = AnovaF(z0, y, classes);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(d));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return f[a] > f[b]; });
    order.resize(static_cast<std::size_t>(spec.top_features));
    std::sort(order.begin(), order.end());
    m.selected = order;
  } else {
    m.selected.resize(static_cast<std::size_t>(d));
    std::iota(m.selected.begin(), m.selected.end(), 0);
  }
  Eigen::MatrixXd z(z0.rows(), static_cast<Eigen::Index>(m.selected.size()));
  for (std::size_t j = 0; j < m.selected.size(); ++j) z.col(static_cast<Eigen::Index>(j)) = z0.col(m.selected[j]);
  switch (spec.kind) {
    case ModelKind::kLda:
      if (!(spec.parameter >= 0 && spec.parameter <= 1)) throw std::invalid_argument("LDA shrinkage must be in [0, 1]");
      FitLda(m, z, y);
      break;
    case ModelKind::kLogistic:
      if (!(spec.parameter > 0)) throw std::invalid_argument("logistic lambda must be positive");
      FitLogistic(m, z, y);
      break;
    case ModelKind::kKnn:
      if (!(spec.parameter >= 1)) throw std::invalid_argument("kNN k must be >= 1");
      m.train_z = z;
      m.train_y = y;
      break;
  }
  return m;
}

std::vector<ModelSpec> DefaultCandidates() {
  std::vector<ModelSpec> out;
  for (int top : {0, 8, 4}) {
    for (double g : {0.2, 0.5, 0.8}) out.push_back({ModelKind::kLda, g, top});
    for (double lambda : {0.01, 0.1, 1.0}) out.push_back({ModelKind::kLogistic, lambda, top});
    for (int k : {1, 3, 5}) out.push_back({ModelKind::kKnn, static_cast<double>(k), top});
  }
  return out;
}

std::vector<CandidateScore> CrossValidate(const std::vector<ModelSpec>& candidates, const Eigen::MatrixXd& x,
                                          const std::vector<int>& y, const std::vector<int>& groups, int classes) {
  const auto n = static_cast<std::size_t>(x.rows());
  if (y.size() != n || (!groups.empty() && groups.size() != n)) throw std::invalid_argument("cross-validation: sizes differ");
  const std::set<int> distinct(groups.begin(), groups.end());
  std::vector<int> fold(n);
  if (distinct.size() >= 2) {
    fold = groups;
  } else {
    std::iota(fold.begin(), fold.end(), 0);
  }
  const std::set<int> folds(fold.begin(), fold.end());
  std::vector<CandidateScore> scores;
  for (const ModelSpec& spec : candidates) scores.push_back({spec, 0, 0});
  for (int f : folds) {
    std::vector<Eigen::Index> train, test;
    for (std::size_t i = 0; i < n; ++i) (fold[i] == f ? test : train).push_back(static_cast<Eigen::Index>(i));
    if (train.empty()) continue;
    Eigen::MatrixXd xt(static_cast<Eigen::Index>(train.size()), x.cols());
    std::vector<int> yt;
    for (std::size_t r = 0; r < train.size(); ++r) xt.row(static_cast<Eigen::Index>(r)) = x.row(train[r]), yt.push_back(y[static_cast<std::size_t>(train[r])]);
    const Standardizer st = Standardizer::Fit(xt);
    const Eigen::MatrixXd zt = st.apply_rows(xt);
    for (CandidateScore& score : scores) {
      const Model model = FitModel(score.spec, zt, yt, classes);
      for (Eigen::Index i : test) {
        const Eigen::VectorXd p = model.probabilities(st.apply(x.row(i).transpose()));
        Eigen::Index best = 0;
        p.maxCoeff(&best);
        const int truth = y[static_cast<std::size_t>(i)];
        score.accuracy += best == truth ? 1 : 0;
        score.mean_log_prob += std::log(std::max(p[truth], 1e-6));
      }
    }
  }
  for (CandidateScore& s : scores) s.accuracy /= static_cast<double>(n), s.mean_log_prob /= static_cast<double>(n);
  return scores;
}

std::size_t BestCandidate(const std::vector<CandidateScore>& scores) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < scores.size(); ++i) {
    const auto& a = scores[i];
    const auto& b = scores[best];
    if (a.accuracy > b.accuracy + 1e-12 || (std::fabs(a.accuracy - b.accuracy) <= 1e-12 && a.mean_log_prob > b.mean_log_prob + 1e-12))
      best = i;
  }
  return best;
}

}  // namespace st::analytics
