#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "proto/messages.h"

namespace tcopt::evaluation {

/// What a worker keeps of a case between its jobs (JobEvaluator::prepare): the case as sent
/// and whatever an evaluator derives from it once instead of for every job.
class PreparedCase {
 public:
  explicit PreparedCase(nlohmann::json content) : content_(std::move(content)) {}
  virtual ~PreparedCase() = default;
  const nlohmann::json& content() const { return content_; }

 private:
  nlohmann::json content_;
};

/// What a worker runs for one job: a case and one set of coefficients in, an outcome out.
/// Implementations are stateless or immutable: evaluate() is called concurrently from the
/// worker's compute threads, and equal inputs give bit-identical outcomes.
class JobEvaluator {
 public:
  virtual ~JobEvaluator() = default;

  /// Names the model and its version. It is part of the campaign store's cache key, so it
  /// must change whenever the same input could give a different outcome.
  virtual std::string model_version() const = 0;

  /// Throws InputError naming the field when the case or the coefficients cannot be
  /// evaluated (the coordinator calls this before accepting a submission).
  virtual void check(const nlohmann::json& case_content,
                     const std::vector<double>& coefficients) const = 0;

  /// Evaluates one job. Never throws for bad input: an invalid case or coefficient set is an
  /// outcome with status invalid_input and a message naming the field.
  virtual proto::Outcome evaluate(const nlohmann::json& case_content,
                                  const std::vector<double>& coefficients) const = 0;

  /// Made once per case by a worker and shared by its compute threads, for every job of the
  /// case. Never throws: what cannot be prepared is found again, and reported as an outcome,
  /// by evaluate(). This default keeps the case as it is.
  virtual std::shared_ptr<const PreparedCase> prepare(nlohmann::json case_content) const {
    return std::make_shared<const PreparedCase>(std::move(case_content));
  }

  /// evaluate() on a case prepare() made (by this evaluator): the same outcome, bit for bit.
  /// This default evaluates the case's content.
  virtual proto::Outcome evaluate(const PreparedCase& prepared,
                                  const std::vector<double>& coefficients) const {
    return evaluate(prepared.content(), coefficients);
  }

  /// A bounded evaluation (proto::Bound, docs/optimiser.md "Bounded evaluations"): the
  /// outcome of evaluate(), or one with status bounded (the QFs then the lower bounds where
  /// the run stopped) as soon as the bound is passed. This default runs the evaluation in
  /// full, which answers any bound: only evaluations whose values are integrals of
  /// non-negative integrands (the simulation) can stop early.
  virtual proto::Outcome evaluate_bounded(const PreparedCase& prepared,
                                          const std::vector<double>& coefficients,
                                          const proto::Bound& bound) const {
    (void)bound;
    return evaluate(prepared, coefficients);
  }
};

/// The evaluation the service runs, the one place that chooses the model: the vehicle-track
/// simulation (SimulationEvaluator), or a case's synthetic analytic problem
/// (SyntheticEvaluator) when the case names one.
std::unique_ptr<JobEvaluator> make_job_evaluator();

}  // namespace tcopt::evaluation
