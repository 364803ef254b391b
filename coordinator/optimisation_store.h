#pragma once
// The hosted optimisations' rows in the campaign store (table optimisations, schema version
// 2): what was submitted, and where each one stands. Their evaluations are the store's
// ordinary campaigns, submitted by the optimisation's own process like any client's.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/campaign_store.h"

namespace tcopt::coordinator {

/// The table's definition, run by CampaignStore in the transaction that creates and
/// migrates the store (a store of schema version 1 gains it there).
const char* optimisations_schema();

/// One hosted optimisation as stored. `state` is queued, running, done, failed or cancelled;
/// running means its process was started by the coordinator that last ran on the store.
struct StoredOptimisation {
  std::int64_t id = 0;
  std::string name;
  std::int64_t budget = 0;  ///< the optimiser's max_evaluations
  std::string objective;    ///< the objective's label, e.g. "QF7"
  std::string state;
  std::int64_t starts = 0;  ///< times its process was started
  std::optional<int> exit_code;
  std::string message;
};

struct OptimisationCreated {
  std::int64_t id = 0;
  bool created = true;  ///< false: the idempotency key was seen before; nothing was added
};

/// Reads and writes the optimisations table through the campaign store's connection. Every
/// change is one transaction, committed before the method returns.
class OptimisationStore {
 public:
  explicit OptimisationStore(CampaignStore& store);

  /// Stores a queued optimisation. A non-empty `idempotency_key` seen before returns that
  /// optimisation (`created` false) and adds nothing; given with another name or case, it is
  /// an InputError naming idempotency_key.
  OptimisationCreated create(const std::string& name, const nlohmann::json& case_content,
                             std::int64_t budget, const std::string& objective,
                             const std::string& idempotency_key);

  std::optional<StoredOptimisation> get(std::int64_t id);

  /// The case as submitted (with its optimisation section); nullopt for an unknown id.
  std::optional<nlohmann::json> case_content(std::int64_t id);

  /// Every queued or running optimisation, oldest first: what a restarted coordinator runs.
  /// Those left running by the previous coordinator are queued again, with `message`.
  std::vector<std::int64_t> restore(const std::string& message);

  /// Its process started: running, one more start, no message.
  void mark_running(std::int64_t id);

  /// Its process ended (done or failed) with `exit_code`, if it is still running: a cancelled
  /// optimisation stays cancelled whatever its process did after the cancel.
  void mark_ended(std::int64_t id, const std::string& state, std::optional<int> exit_code,
                  const std::string& message);

  /// Cancels a queued or running optimisation; returns its state afterwards (cancelled, or the
  /// done or failed it had already reached), nullopt for an unknown id.
  std::optional<std::string> cancel(std::int64_t id);

 private:
  template <class F>
  auto transaction(F&& body);

  sqlite3* db_;
};

}  // namespace tcopt::coordinator
