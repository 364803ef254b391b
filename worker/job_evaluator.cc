#include "worker/job_evaluator.h"

#include "worker/simulation_evaluator.h"

namespace tcopt::worker {

std::unique_ptr<JobEvaluator> make_job_evaluator() {
  return std::make_unique<SimulationEvaluator>();
}

}  // namespace tcopt::worker
