// One push's inference (the numbers of `phri infer`), relevance models and their fitting, and
// the scoring of recorded pushes (the rows of `phri score-recorded`).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <phri/config/inference_config.hpp>
#include <phri/experiment/push_inference.hpp>
#include <phri/experiment/recorded_scoring.hpp>
#include <phri/inference/relevance_fit.hpp>
#include <phri/util/error.hpp>
#include "bindings.hpp"

namespace phri::python {
namespace {

py::object fromJson(const nlohmann::json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

InferenceConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  return loadInferenceConfig(path.empty() ? defaultInferenceConfigPath() : path, overrides);
}

py::dict featureDict(const FeatureEstimate& f, double u_h_norm2) {
  py::dict d;
  d["delta_phi"] = f.delta_phi;
  d["u_star"] = f.u_star;
  d["u_star_norm2"] = f.u_star_norm2;
  d["u_h_norm2"] = u_h_norm2;
  d["beta"] = f.beta;
  d["p_relevant"] = f.p_relevant;
  d["log_likelihood_ratio"] = f.log_likelihood_ratio;
  d["status"] = toString(f.status());
  d["iterations"] = f.correction.iterations;
  d["constraint_residual"] = f.correction.constraint_residual;
  d["stationarity"] = f.correction.stationarity;
  return d;
}

py::dict thetaDict(const std::vector<std::string>& names, const Eigen::VectorXd& theta) {
  py::dict d;
  for (size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = theta[static_cast<Eigen::Index>(i)];
  return d;
}

py::dict infer(const Task& task, const Trajectory& plan, double push_time, const Eigen::VectorXd& u_h,
               const std::vector<std::string>& known, const std::optional<Eigen::VectorXd>& theta,
               const std::optional<InferenceConfig>& config) {
  const InferenceConfig cfg = config ? *config : loadConfig("", {});
  const PushInference r = inferPush(task, plan, push_time, u_h, known, theta.value_or(Eigen::VectorXd()), cfg);
  py::dict features;
  for (const FeatureEstimate& f : r.estimate.features) features[py::str(f.name)] = featureDict(f, r.estimate.u_h_norm2);
  py::dict out;
  out["features"] = features;
  out["theta_fixed"] = thetaDict(r.features, r.theta_fixed);
  out["theta_adaptive"] = thetaDict(r.features, r.theta_adaptive);
  out["variant"] = toString(cfg.estimator.variant);
  out["solver"] = cfg.estimator.solver;
  out["window_start"] = r.estimate.window_start;
  return out;
}

std::pair<RelevanceModel, py::object> fit(const std::vector<std::string>& feature, const std::vector<bool>& relevant,
                                          const Eigen::VectorXd& beta, const std::optional<std::vector<int>>& k,
                                          const std::string& variant, int min_samples_per_k, const std::string& source) {
  const size_t n = feature.size();
  if (relevant.size() != n || static_cast<size_t>(beta.size()) != n || (k && k->size() != n)) {
    throw InputError("fit_relevance", "feature, relevant, beta (and k) must have one entry per sample; got " +
                                          std::to_string(n) + ", " + std::to_string(relevant.size()) + ", " +
                                          std::to_string(beta.size()) + (k ? ", " + std::to_string(k->size()) : ""));
  }
  if (min_samples_per_k < 2) throw InputError("min_samples_per_k", "must be at least 2");
  std::vector<RelevanceSample> samples(n);
  for (size_t i = 0; i < n; ++i) {
    if (!(beta[static_cast<Eigen::Index>(i)] > 0.0) || !std::isfinite(beta[static_cast<Eigen::Index>(i)])) {
      throw InputError("beta", "sample " + std::to_string(i) + " is not positive and finite (a χ² fit needs β̂ > 0)");
    }
    if (k && (*k)[i] < 1) throw InputError("k", "sample " + std::to_string(i) + " is not a positive integer");
    samples[i] = {feature[i], relevant[i], beta[static_cast<Eigen::Index>(i)], k ? (*k)[i] : 0};
  }
  RelevanceFitOptions options;
  options.variant = parseBetaVariant(variant, "variant");
  options.min_samples_per_k = min_samples_per_k;
  options.source = source;
  RelevanceFitResult result = fitRelevance(samples, options);
  return {std::move(result.model), fromJson(result.report)};
}

/// score-recorded's rows as columns: numpy arrays for numbers, lists for names.
py::dict scoreRecorded(const std::string& path, const Task& task, const std::optional<InferenceConfig>& config) {
  const InferenceConfig cfg = config ? *config : loadConfig("", {});
  const RecordedPushFile data = readRecordedPushes(path, task.robot->dof(), task.deformation_window, task.deformation_mu);
  if (data.pushes.empty()) throw InputError(path, "has no valid pushes");
  const std::vector<ScoredFeature> rows = scoreRecordedPushes(data, task, cfg);
  const auto n = static_cast<Eigen::Index>(rows.size());
  std::map<std::string, Eigen::VectorXd> numbers;
  for (const char* name : {"push", "participant", "relevant", "known_count", "delta_phi", "authors_delta_phi", "u_h_norm2",
                           "u_star_norm2", "beta_authors", "beta_paper", "authors_beta", "p_relevant",
                           "log_likelihood_ratio", "p_relevant_sequential", "run_position"}) {
    numbers[name] = Eigen::VectorXd(n);
  }
  std::vector<std::string> run, corrected, feature, status;
  for (Eigen::Index i = 0; i < n; ++i) {
    const ScoredFeature& r = rows[static_cast<size_t>(i)];
    numbers["push"][i] = r.push;
    numbers["participant"][i] = r.participant;
    numbers["relevant"][i] = r.relevant;
    numbers["known_count"][i] = r.known_count;
    numbers["delta_phi"][i] = r.delta_phi;
    numbers["authors_delta_phi"][i] = r.authors_delta_phi;
    numbers["u_h_norm2"][i] = r.u_h_norm2;
    numbers["u_star_norm2"][i] = r.u_star_norm2;
    numbers["beta_authors"][i] = r.beta_authors;
    numbers["beta_paper"][i] = r.beta_paper;
    numbers["authors_beta"][i] = r.authors_beta;
    numbers["p_relevant"][i] = r.p_relevant;
    numbers["log_likelihood_ratio"][i] = r.log_likelihood_ratio;
    numbers["p_relevant_sequential"][i] = r.p_relevant_sequential;
    numbers["run_position"][i] = r.run_position;
    run.push_back(r.run);
    corrected.push_back(r.corrected);
    feature.push_back(r.feature);
    status.push_back(toString(r.status));
  }
  py::dict out;
  for (const auto& [name, column] : numbers) out[py::str(name)] = column;
  out["run"] = run;
  out["corrected"] = corrected;
  out["feature"] = feature;
  out["status"] = status;
  out["rejected"] = data.rejected;
  return out;
}

template <class F>
py::array_t<double> overBeta(const py::array_t<double, py::array::c_style | py::array::forcecast>& beta, F&& f) {
  py::array_t<double> out(beta.request().shape);
  const double* in = beta.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < beta.size(); ++i) o[i] = f(in[i]);
  return out;
}

}  // namespace

void bindInference(py::module_& m) {
  py::class_<RelevanceModel>(m, "RelevanceModel", "P(r | β̂) per feature from χ² likelihoods P(β̂ | r) and a prior P(r).")
      .def_static("load", &RelevanceModel::load, py::arg("path"))
      .def("save", &RelevanceModel::save, py::arg("path"), py::arg("comment") = "")
      .def_property_readonly("variant", [](const RelevanceModel& r) { return toString(r.variant); })
      .def_readwrite("prior_relevant", &RelevanceModel::prior_relevant)
      .def_property_readonly("features",
                             [](const RelevanceModel& r) {
                               py::dict d;
                               for (const auto& [name, f] : r.features) {
                                 d[py::str(name)] = py::dict(py::arg("relevant") = py::make_tuple(f.relevant.df, f.relevant.scale),
                                                             py::arg("irrelevant") = py::make_tuple(f.irrelevant.df, f.irrelevant.scale));
                               }
                               return d;
                             },
                             "pooled fits per feature: {relevant: (df, scale), irrelevant: (df, scale)}")
      .def_property_readonly(
          "chance_efficiency", [](const RelevanceModel& r) { return r.chance_efficiency.rates; },
          "per feature, the mean share ‖u*‖²/‖u_H‖² of pushes about other features that changed it "
          "(docs/misspecification.md); empty when the file has none")
      .def(
          "probability_relevant",
          [](const RelevanceModel& r, const std::string& feature, const py::array_t<double, py::array::c_style | py::array::forcecast>& beta,
             int k) { return overBeta(beta, [&](double b) { return r.probabilityRelevant(feature, b, k); }); },
          py::arg("feature"), py::arg("beta"), py::arg("k") = 0, "P(r = 1 | β̂) for each β̂ ≥ 0 (k: the hypothesis-space size, 0: pooled)")
      .def(
          "log_likelihood_ratio",
          [](const RelevanceModel& r, const std::string& feature, const py::array_t<double, py::array::c_style | py::array::forcecast>& beta,
             int k) { return overBeta(beta, [&](double b) { return r.logLikelihoodRatio(feature, b, k); }); },
          py::arg("feature"), py::arg("beta"), py::arg("k") = 0, "log P(β̂ | r = 1) − log P(β̂ | r = 0) for each β̂ ≥ 0");

  py::class_<InferenceConfig>(m, "InferenceConfig", "An inference config: β̂ variant and solver, relevance model, learner gains.")
      .def(py::init(&loadConfig), py::arg("path") = "", py::arg("overrides") = std::vector<std::string>{},
           "Loads a config (default: the shipped config/inference.yaml); overrides are 'key=value' strings.")
      .def_property_readonly("variant", [](const InferenceConfig& c) { return toString(c.estimator.variant); })
      .def_property_readonly("solver", [](const InferenceConfig& c) { return c.estimator.solver; })
      .def_readonly("relevance_model_path", &InferenceConfig::relevance_model_path)
      .def_readwrite("relevance", &InferenceConfig::relevance);

  m.def("infer", &infer, py::arg("task"), py::arg("plan"), py::arg("push_time"), py::arg("u_h"),
        py::arg("known") = std::vector<std::string>{}, py::arg("theta") = py::none(), py::arg("config") = py::none(),
        "One push's inference, the numbers of `phri infer`: u_h (N·m) at trajectory time push_time (s) on the plan "
        "being tracked. known: the hypothesis space (default every learnable feature); theta: θ̂ before the push "
        "(default zeros); config: an InferenceConfig (default the shipped one). Returns {features: {name: {delta_phi, "
        "u_star, u_star_norm2, u_h_norm2, beta, p_relevant, log_likelihood_ratio, status, ...}}, theta_fixed, "
        "theta_adaptive, variant, solver, window_start}.");
  m.def("fit_relevance", &fit, py::arg("feature"), py::arg("relevant"), py::arg("beta"), py::arg("k") = py::none(),
        py::arg("variant") = "authors", py::arg("min_samples_per_k") = 20, py::arg("source") = "python",
        "Maximum-likelihood χ² fits of P(β̂ | r) per feature (and per hypothesis-space size k) from labelled samples, "
        "as `phri fit-relevance`. Returns (RelevanceModel, report).");
  m.def("score_recorded", &scoreRecorded, py::arg("path"), py::arg("task"), py::arg("config") = py::none(),
        "Scores every recorded push of a file (the authors' pilot-data schema) with phri's β-estimator, one row per push "
        "and known feature, as `phri score-recorded` does. Returns columns: numpy arrays and lists of names.");
}

}  // namespace phri::python
