#include "coordinator/optimisation_store.h"

#include <sqlite3.h>

#include <chrono>

#include "common/util/input_error.h"
#include "coordinator/sqlite_statement.h"
#include "proto/case_hash.h"

namespace tcopt::coordinator {
namespace {

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void exec(sqlite3* db, const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError("campaign store: " + message);
  }
}

/// Every column of StoredOptimisation, in the order read_row() reads them.
constexpr const char* kColumns =
    "SELECT id, name, budget, objective, state, starts, exit_code, message FROM optimisations ";

StoredOptimisation read_row(Statement& q) {
  StoredOptimisation o;
  o.id = q.integer(0);
  o.name = q.text(1);
  o.budget = q.integer(2);
  o.objective = q.text(3);
  o.state = q.text(4);
  o.starts = q.integer(5);
  if (!q.is_null(6)) o.exit_code = static_cast<int>(q.integer(6));
  o.message = q.text(7);
  return o;
}

}  // namespace

const char* optimisations_schema() {
  // idempotency_key is NULL without one (SQLite's UNIQUE lets NULLs repeat); 'submission' is
  // what the key stands for (a hash of the name and the case), to refuse a reused key.
  return R"sql(
CREATE TABLE IF NOT EXISTS optimisations(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  case_content TEXT NOT NULL,
  budget INTEGER NOT NULL,
  objective TEXT NOT NULL,
  idempotency_key TEXT UNIQUE,
  submission TEXT NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  created_unix_s REAL NOT NULL,
  started_unix_s REAL,
  ended_unix_s REAL,
  starts INTEGER NOT NULL DEFAULT 0,
  exit_code INTEGER,
  message TEXT NOT NULL DEFAULT '');
)sql";
}

OptimisationStore::OptimisationStore(CampaignStore& store) : db_(store.connection()) {}

template <class F>
auto OptimisationStore::transaction(F&& body) {
  exec(db_, "BEGIN IMMEDIATE");
  try {
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      exec(db_, "COMMIT");
    } else {
      auto result = body();
      exec(db_, "COMMIT");
      return result;
    }
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

OptimisationCreated OptimisationStore::create(const std::string& name,
                                              const nlohmann::json& case_content,
                                              std::int64_t budget, const std::string& objective,
                                              const std::string& idempotency_key) {
  const std::string submission =
      proto::case_hash(nlohmann::json{{"name", name}, {"case", proto::case_hash(case_content)}});
  return transaction([&] {
    if (!idempotency_key.empty()) {
      Statement earlier(db_, "SELECT id, submission FROM optimisations WHERE idempotency_key = ?1");
      earlier.bind(1, idempotency_key);
      if (earlier.step()) {
        if (earlier.text(1) != submission) {
          throw InputError("idempotency_key", "'" + idempotency_key +
                                                  "' was given with another submission "
                                                  "(optimisation " +
                                                  std::to_string(earlier.integer(0)) + ")");
        }
        return OptimisationCreated{earlier.integer(0), false};
      }
    }
    Statement insert(db_,
                     "INSERT INTO optimisations(name, case_content, budget, objective, "
                     "idempotency_key, submission, state, created_unix_s) "
                     "VALUES (?1, ?2, ?3, ?4, NULLIF(?5, ''), ?6, 'queued', ?7)");
    insert.bind(1, name).bind(2, case_content.dump()).bind(3, budget).bind(4, objective);
    insert.bind(5, idempotency_key).bind(6, submission).bind(7, unix_now_s()).run();
    return OptimisationCreated{sqlite3_last_insert_rowid(db_), true};
  });
}

std::optional<StoredOptimisation> OptimisationStore::get(std::int64_t id) {
  Statement q(db_, (std::string(kColumns) + "WHERE id = ?1").c_str());
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return read_row(q);
}

std::optional<nlohmann::json> OptimisationStore::case_content(std::int64_t id) {
  Statement q(db_, "SELECT case_content FROM optimisations WHERE id = ?1");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return nlohmann::json::parse(q.text(0));
}

std::vector<std::int64_t> OptimisationStore::restore(const std::string& message) {
  return transaction([&] {
    Statement(db_,
              "UPDATE optimisations SET state = 'queued', message = ?1 WHERE state = 'running'")
        .bind(1, message)
        .run();
    Statement q(db_, "SELECT id FROM optimisations WHERE state = 'queued' ORDER BY id");
    std::vector<std::int64_t> ids;
    while (q.step()) ids.push_back(q.integer(0));
    return ids;
  });
}

void OptimisationStore::mark_running(std::int64_t id) {
  transaction([&] {
    Statement(db_,
              "UPDATE optimisations SET state = 'running', starts = starts + 1, message = '', "
              "started_unix_s = ?2 WHERE id = ?1 AND state = 'queued'")
        .bind(1, id)
        .bind(2, unix_now_s())
        .run();
  });
}

void OptimisationStore::mark_ended(std::int64_t id, const std::string& state,
                                   std::optional<int> exit_code, const std::string& message) {
  transaction([&] {
    Statement(db_,
              "UPDATE optimisations SET state = ?2, exit_code = CASE WHEN ?3 THEN ?4 END, "
              "message = ?5, ended_unix_s = ?6 WHERE id = ?1 AND state = 'running'")
        .bind(1, id)
        .bind(2, state)
        .bind(3, std::int64_t{exit_code.has_value()})
        .bind(4, std::int64_t{exit_code.value_or(0)})
        .bind(5, message)
        .bind(6, unix_now_s())
        .run();
  });
}

std::optional<std::string> OptimisationStore::cancel(std::int64_t id) {
  return transaction([&]() -> std::optional<std::string> {
    Statement(db_,
              "UPDATE optimisations SET state = 'cancelled', message = 'cancelled by a client', "
              "ended_unix_s = ?2 WHERE id = ?1 AND state IN ('queued', 'running')")
        .bind(1, id)
        .bind(2, unix_now_s())
        .run();
    Statement q(db_, "SELECT state FROM optimisations WHERE id = ?1");
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    return q.text(0);
  });
}

}  // namespace tcopt::coordinator
