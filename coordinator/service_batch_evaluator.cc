#include "coordinator/service_batch_evaluator.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "coordinator/progress_line.h"
#include "coordinator/service_client.h"

namespace tcopt::coordinator {

Evaluation to_evaluation(const proto::CampaignResult& result) {
  Evaluation e;
  e.coefficients = result.coefficients;
  e.status = result.outcome.status;
  e.values = result.outcome.qf;
  e.values.insert(result.outcome.criteria.begin(), result.outcome.criteria.end());
  e.message = result.outcome.message;
  e.from_store = result.from_store;
  return e;
}

struct ServiceBatchEvaluator::Impl {
  nlohmann::json case_content;
  ServiceEvaluatorOptions options;
  std::unique_ptr<LocalService> local;  // only when no endpoint was given
  std::string endpoint;
  std::unique_ptr<ServiceClient> client;
};

ServiceBatchEvaluator::ServiceBatchEvaluator(nlohmann::json case_content,
                                             ServiceEvaluatorOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->case_content = std::move(case_content);
  impl_->options = std::move(options);
  if (impl_->options.api_endpoint.empty()) {
    impl_->local = std::make_unique<LocalService>(impl_->options.local);
    impl_->endpoint = impl_->local->api_endpoint();
  } else {
    impl_->endpoint = impl_->options.api_endpoint;
  }
  impl_->client = std::make_unique<ServiceClient>(impl_->endpoint, impl_->options.keys,
                                                  impl_->options.request_timeout_s);
}

ServiceBatchEvaluator::~ServiceBatchEvaluator() = default;

const std::string& ServiceBatchEvaluator::api_endpoint() const { return impl_->endpoint; }

std::vector<Evaluation> ServiceBatchEvaluator::evaluate(
    const std::vector<std::vector<double>>& batch) {
  if (batch.empty()) return {};
  if (impl_->options.to_job_case) return evaluate_as_cases(batch);
  proto::SubmitRequest request;
  request.case_content = impl_->case_content;
  if (impl_->options.to_job_coefficients) {
    for (const auto& x : batch)
      request.coefficient_sets.push_back(impl_->options.to_job_coefficients(x));
  } else {
    request.coefficient_sets = batch;
  }
  const auto submitted = impl_->client->submit(request);
  std::unique_ptr<ProgressLine> line;
  if (impl_->options.progress) line = std::make_unique<ProgressLine>("evaluations");
  const auto results =
      impl_->client->wait_for_results(submitted.campaign, impl_->options.batch_timeout_s, 0.01,
                                      [&](std::int64_t done, std::int64_t total) {
                                        if (line) line->update(done, total);
                                      });
  std::vector<Evaluation> out(batch.size());
  std::vector<bool> seen(batch.size(), false);
  for (const auto& r : results) {
    const auto i = static_cast<std::size_t>(r.index);
    if (i >= batch.size() || seen[i]) {
      throw std::runtime_error("campaign " + std::to_string(submitted.campaign) +
                               " returned an unexpected index " + std::to_string(r.index));
    }
    seen[i] = true;
    out[i] = to_evaluation(r);
    out[i].coefficients = batch[i];  // as the optimiser gave them
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (!seen[i]) {
      throw std::runtime_error("campaign " + std::to_string(submitted.campaign) +
                               " completed without a result for set " + std::to_string(i) +
                               " (cancelled?)");
    }
  }
  return out;
}

std::vector<Evaluation> ServiceBatchEvaluator::evaluate_as_cases(
    const std::vector<std::vector<double>>& batch) {
  std::vector<std::int64_t> campaigns;
  for (const auto& x : batch) {
    proto::SubmitRequest request;
    request.case_content = impl_->options.to_job_case(x);
    request.coefficient_sets = {{}};
    campaigns.push_back(impl_->client->submit(request).campaign);
  }
  // The batch as a whole has batch_timeout_s, as a one-campaign batch does.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(impl_->options.batch_timeout_s);
  std::vector<Evaluation> out;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const double left_s = std::max(
        0.01,
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count());
    const auto results = impl_->client->wait_for_results(campaigns[i], left_s, 0.01, {});
    if (results.size() != 1) {
      throw std::runtime_error("campaign " + std::to_string(campaigns[i]) + " returned " +
                               std::to_string(results.size()) + " results for one job");
    }
    out.push_back(to_evaluation(results.front()));
    out.back().coefficients = batch[i];
  }
  return out;
}

}  // namespace tcopt::coordinator
