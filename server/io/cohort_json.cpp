#include "server/io/cohort_json.h"

#include <fstream>
#include <stdexcept>

namespace st::server {

namespace {

using nlohmann::json;
namespace sa = st::analytics;

json Vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v[i]) ? json(v[i]) : json(nullptr));
  return a;
}

json Matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(Vector(m.row(i).transpose()));
  return rows;
}

const char* KindName(sa::ModelKind k) {
  return k == sa::ModelKind::kLda ? "lda" : k == sa::ModelKind::kLogistic ? "logistic" : "knn";
}

// Field access whose errors say where the cohort file is wrong.
struct Reader {
  const std::string& source;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::invalid_argument(source + ": field '" + field + "' " + what);
  }
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path + key, "is missing");
    return j.at(key);
  }
  double number(const json& j, const std::string& field) const {
    if (j.is_null()) return -std::numeric_limits<double>::infinity();  // absent class bias
    if (!j.is_number()) fail(field, "must be a number");
    return j.get<double>();
  }
  Eigen::VectorXd vector(const json& j, const std::string& field) const {
    if (!j.is_array()) fail(field, "must be an array of numbers");
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(j[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  Eigen::MatrixXd matrix(const json& j, const std::string& field, Eigen::Index cols) const {
    if (!j.is_array()) fail(field, "must be an array of rows");
    Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), cols);
    for (std::size_t i = 0; i < j.size(); ++i) {
      const Eigen::VectorXd r = vector(j[i], field + "[" + std::to_string(i) + "]");
      if (r.size() != cols) fail(field, "row " + std::to_string(i) + " must have " + std::to_string(cols) + " values");
      m.row(static_cast<Eigen::Index>(i)) = r.transpose();
    }
    return m;
  }
  sa::ModelSpec spec(const json& j, const std::string& path) const {
    sa::ModelSpec s;
    const json& kind = at(j, "kind", path);
    const std::string k = kind.is_string() ? kind.get<std::string>() : "";
    if (k == "lda") s.kind = sa::ModelKind::kLda;
    else if (k == "logistic") s.kind = sa::ModelKind::kLogistic;
    else if (k == "knn") s.kind = sa::ModelKind::kKnn;
    else fail(path + "kind", "must be lda, logistic or knn");
    s.parameter = number(at(j, "parameter", path), path + "parameter");
    const json& top = at(j, "top_features", path);
    if (!top.is_number_integer()) fail(path + "top_features", "must be an integer");
    s.top_features = top.get<int>();
    return s;
  }
};

json Spec(const sa::ModelSpec& s) {
  return {{"kind", KindName(s.kind)}, {"parameter", s.parameter}, {"top_features", s.top_features}, {"name", s.name()}};
}

}  // namespace

json CohortToJson(const sa::Cohort& c) {
  json selection = json::array();
  for (const auto& s : c.selection)
    selection.push_back({{"model", Spec(s.spec)}, {"cv_accuracy", s.accuracy}, {"cv_mean_log_prob", s.mean_log_prob}});
  json reference = json::object();
  for (const auto& [metric, by_level] : c.reference)
    for (const auto& [level, d] : by_level) reference[metric][level] = {{"mean", d.mean}, {"sd", d.sd}, {"values", d.values}};
  json selected = json::array();
  for (auto i : c.model.selected) selected.push_back(i);
  json model = {{"spec", Spec(c.model.spec)}, {"classes", c.model.classes}, {"selected", selected}};
  if (c.model.spec.kind == sa::ModelKind::kKnn) {
    model["train_z"] = Matrix(c.model.train_z);
    model["train_y"] = c.model.train_y;
  } else {
    model["weights"] = Matrix(c.model.weights);
    model["bias"] = Vector(c.model.bias);
  }
  json levels = json::array();
  for (const char* l : sa::kSkillLevels) levels.push_back(l);
  return {{"format", "smart-trocar cohort 1"},
          {"task", c.task},
          {"levels", levels},
          {"trials", c.trials},
          {"features", c.features},
          {"log_scaled", c.log_scaled},
          {"log_floor", c.log_floor},
          {"standardizer", {{"mean", Vector(c.standardizer.mean)}, {"sd", Vector(c.standardizer.sd)}}},
          {"model", model},
          {"chosen", c.chosen},
          {"selection", selection},
          {"reference", reference}};
}

sa::Cohort CohortFromJson(const json& j, const std::string& source) {
  const Reader r{source};
  sa::Cohort c;
  const json& format = r.at(j, "format", "");
  if (format != "smart-trocar cohort 1") r.fail("format", "must be 'smart-trocar cohort 1'");
  c.task = r.at(j, "task", "").get<std::string>();
  c.trials = r.at(j, "trials", "").get<std::vector<std::string>>();
  c.features = r.at(j, "features", "").get<std::vector<std::string>>();
  c.log_scaled = r.at(j, "log_scaled", "").get<std::vector<bool>>();
  if (c.log_scaled.size() != c.features.size()) r.fail("log_scaled", "must have one entry per feature");
  const Eigen::VectorXd floors = r.vector(r.at(j, "log_floor", ""), "log_floor");
  c.log_floor.assign(floors.data(), floors.data() + floors.size());
  if (c.log_floor.size() != c.features.size()) r.fail("log_floor", "must have one entry per feature");
  for (std::size_t i = 0; i < c.features.size(); ++i)
    if (c.log_scaled[i] && !(c.log_floor[i] > 0)) r.fail("log_floor", "must be positive for log-scaled features");
  const auto d = static_cast<Eigen::Index>(c.features.size());
  const json& st = r.at(j, "standardizer", "");
  c.standardizer.mean = r.vector(r.at(st, "mean", "standardizer."), "standardizer.mean");
  c.standardizer.sd = r.vector(r.at(st, "sd", "standardizer."), "standardizer.sd");
  if (c.standardizer.mean.size() != d || c.standardizer.sd.size() != d) r.fail("standardizer", "must have one value per feature");
  if ((c.standardizer.sd.array() <= 0).any()) r.fail("standardizer.sd", "must be positive");
  const json& m = r.at(j, "model", "");
  c.model.spec = r.spec(r.at(m, "spec", "model."), "model.spec.");
  c.model.classes = r.at(m, "classes", "model.").get<int>();
  if (c.model.classes != 3) r.fail("model.classes", "must be 3 (N, I, E)");
  for (const auto& i : r.at(m, "selected", "model.")) {
    const auto v = i.get<Eigen::Index>();
    if (v < 0 || v >= d) r.fail("model.selected", "holds a feature index out of range");
    c.model.selected.push_back(v);
  }
  const auto k = static_cast<Eigen::Index>(c.model.selected.size());
  if (c.model.spec.kind == sa::ModelKind::kKnn) {
    c.model.train_z = r.matrix(r.at(m, "train_z", "model."), "model.train_z", k);
    c.model.train_y = r.at(m, "train_y", "model.").get<std::vector<int>>();
    if (c.model.train_y.size() != static_cast<std::size_t>(c.model.train_z.rows()) || c.model.train_y.empty())
      r.fail("model.train_y", "must have one label per training vector");
    for (int y : c.model.train_y)
      if (y < 0 || y > 2) r.fail("model.train_y", "labels must be 0, 1 or 2");
  } else {
    c.model.weights = r.matrix(r.at(m, "weights", "model."), "model.weights", k);
    c.model.bias = r.vector(r.at(m, "bias", "model."), "model.bias");
    if (c.model.weights.rows() != 3 || c.model.bias.size() != 3) r.fail("model.weights", "must have one row per level");
  }
  for (const auto& s : r.at(j, "selection", "")) {
    sa::CandidateScore cs;
    cs.spec = r.spec(r.at(s, "model", "selection[]."), "selection[].model.");
    cs.accuracy = r.number(r.at(s, "cv_accuracy", "selection[]."), "selection[].cv_accuracy");
    cs.mean_log_prob = r.number(r.at(s, "cv_mean_log_prob", "selection[]."), "selection[].cv_mean_log_prob");
    c.selection.push_back(cs);
  }
  c.chosen = r.at(j, "chosen", "").get<std::size_t>();
  if (c.chosen >= c.selection.size()) r.fail("chosen", "must index selection");
  for (const auto& [metric, by_level] : r.at(j, "reference", "").items())
    for (const auto& [level, dist] : by_level.items()) {
      sa::ReferenceDistribution rd;
      const std::string path = "reference." + metric + "." + level + ".";
      rd.mean = r.number(r.at(dist, "mean", path), path + "mean");
      rd.sd = r.number(r.at(dist, "sd", path), path + "sd");
      rd.values = r.at(dist, "values", path).get<std::vector<double>>();
      c.reference[metric][level] = std::move(rd);
    }
  return c;
}

sa::Cohort LoadCohort(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be opened");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  try {
    return CohortFromJson(j, path.string());
  } catch (const json::exception& e) {
    throw std::invalid_argument(path.string() + ": malformed cohort (" + e.what() + ")");
  }
}

}  // namespace st::server
