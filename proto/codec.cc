#include "proto/codec.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <type_traits>

#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "proto/case_hash.h"
#include "proto/printable.h"
#include "proto/protocol.h"

namespace tcopt::proto {
namespace {

using nlohmann::json;

// ---- encoding -------------------------------------------------------------------------

json outcome_json(const Outcome& o) {
  json j = {{"status", std::string(sim::to_string(o.status))},
            {"qf", o.qf},
            {"criteria", o.criteria},
            {"solver", o.solver}};
  if (!o.message.empty()) j["message"] = o.message;
  return j;
}

json sweep_json(const std::vector<SweepAxis>& axes) {
  json list = json::array();
  for (const auto& a : axes) list.push_back({{"from", a.from}, {"to", a.to}, {"count", a.count}});
  return list;
}

json bound_json(const Bound& b) { return {{"value", b.value}, {"above", b.above}}; }

json body(const Job& m) {
  json j = {{"job_id", m.job_id},
            {"token", m.token},
            {"case_hash", m.case_hash},
            {"coefficients", m.coefficients}};
  if (m.case_content) j["case"] = *m.case_content;
  if (m.bound) j["bound"] = bound_json(*m.bound);
  return j;
}
json body(const Result& m) {
  return {{"job_id", m.job_id},
          {"token", m.token},
          {"outcome", outcome_json(m.outcome)},
          {"worker_id", m.worker_id},
          {"evaluate_s", m.evaluate_s}};
}
json body(const Ready& m) {
  return {{"worker_id", m.worker_id},
          {"slots", m.slots},
          {"model_version", m.model_version},
          {"host", m.host},
          {"pid", m.pid}};
}
json body(const Heartbeat& m) {
  json running = json::array();
  for (const auto& h : m.running) running.push_back({{"job_id", h.job_id}, {"token", h.token}});
  json j = {{"sender_id", m.sender_id}, {"running", running}};
  if (!m.last_job.empty()) j["last_job"] = m.last_job;
  return j;
}
json body(const Error& m) { return {{"code", m.code}, {"message", m.message}}; }
json body(const SubmitRequest& m) {
  json j = {{"case", m.case_content}};
  if (!m.idempotency_key.empty()) j["idempotency_key"] = m.idempotency_key;
  if (m.priority != 0) j["priority"] = m.priority;
  if (m.bound) j["bound"] = bound_json(*m.bound);
  if (!m.bounds.empty()) {
    json list = json::array();
    for (const auto& b : m.bounds) list.push_back(b ? bound_json(*b) : json(nullptr));
    j["bounds"] = list;
  }
  if (!m.sweep.empty()) {
    j["sweep"] = sweep_json(m.sweep);
  } else {
    j["coefficient_sets"] = m.coefficient_sets;
  }
  return j;
}
json body(const SubmitReply& m) {
  return {{"campaign", m.campaign},
          {"jobs", m.jobs},
          {"from_store", m.from_store},
          {"case_hash", m.case_hash}};
}
json body(const StatusRequest& m) { return {{"campaign", m.campaign}}; }
json body(const StatusReply& m) {
  return {{"campaign", m.campaign},
          {"total", m.total},
          {"done", m.done},
          {"queued", m.queued},
          {"running", m.running},
          {"cancelled", m.cancelled},
          {"workers", m.workers},
          {"refused", m.refused},
          {"dropped_results", m.dropped_results},
          {"dropped_claims", m.dropped_claims},
          {"dropped_sends", m.dropped_sends},
          {"expired_jobs", m.expired_jobs},
          {"dispatched", m.dispatched},
          {"commits", m.commits},
          {"committed", m.committed},
          {"dispatch_p50_us", m.dispatch_p50_us},
          {"dispatch_p99_us", m.dispatch_p99_us},
          {"queue_wait_p50_us", m.queue_wait_p50_us},
          {"queue_wait_p99_us", m.queue_wait_p99_us},
          {"held_requests", m.held_requests}};
}
json body(const ResultsRequest& m) {
  json j = {{"campaign", m.campaign}, {"after_seq", m.after_seq}};
  if (m.wait_s > 0.0) j["wait_s"] = m.wait_s;
  return j;
}
json body(const CancelRequest& m) { return {{"campaign", m.campaign}}; }
json body(const CancelReply& m) { return {{"campaign", m.campaign}, {"cancelled", m.cancelled}}; }
json body(const ProgressReport& m) {
  json points = json::array();
  for (const auto& p : m.points) points.push_back({p.evaluation, p.objective, p.ok});
  json j = {{"study", m.study},   {"label", m.label}, {"kind", m.kind},  {"objective", m.objective},
            {"budget", m.budget}, {"state", m.state}, {"points", points}};
  if (m.best_objective) {
    j["best"] = {{"objective", *m.best_objective},
                 {"coefficients", m.best_coefficients},
                 {"coefficient_names", m.coefficient_names}};
  }
  if (!m.best_shape.empty()) {
    json l = json::array(), k = json::array(), h = json::array();
    for (const auto& s : m.best_shape) {
      l.push_back(s.l_m);
      k.push_back(s.k_1pm);
      h.push_back(s.h_m);
    }
    j["best_shape"] = {{"l_m", l}, {"k_1pm", k}, {"h_m", h}};
  }
  return j;
}
json body(const ProgressReply& m) { return {{"study", m.study}}; }

template <class T>
constexpr std::string_view name_of() {
  if constexpr (std::is_same_v<T, Job>) return type::kJob;
  if constexpr (std::is_same_v<T, Result>) return type::kResult;
  if constexpr (std::is_same_v<T, Ready>) return type::kReady;
  if constexpr (std::is_same_v<T, Heartbeat>) return type::kHeartbeat;
  if constexpr (std::is_same_v<T, Error>) return type::kError;
  if constexpr (std::is_same_v<T, SubmitRequest>) return type::kSubmit;
  if constexpr (std::is_same_v<T, SubmitReply>) return type::kSubmitReply;
  if constexpr (std::is_same_v<T, StatusRequest>) return type::kStatus;
  if constexpr (std::is_same_v<T, StatusReply>) return type::kStatusReply;
  if constexpr (std::is_same_v<T, ResultsRequest>) return type::kResults;
  if constexpr (std::is_same_v<T, ResultsReply>) return type::kResultsReply;
  if constexpr (std::is_same_v<T, CancelRequest>) return type::kCancel;
  if constexpr (std::is_same_v<T, CancelReply>) return type::kCancelReply;
  if constexpr (std::is_same_v<T, ProgressReport>) return type::kProgress;
  if constexpr (std::is_same_v<T, ProgressReply>) return type::kProgressReply;
}

// ---- decoding -------------------------------------------------------------------------

bool is_identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

std::string read_id(JsonReader& r, std::string_view key) {
  std::string id = r.string(key);
  if (id.empty() || id.size() > kMaxIdLength) {
    throw InputError(r.field(key), "must have 1.." + std::to_string(kMaxIdLength) +
                                       " characters, got " + std::to_string(id.size()));
  }
  for (char c : id) {
    if (!is_identifier_char(c) && c != '-' && c != '.' && c != ':') {
      throw InputError(r.field(key), "'" + id + "' may hold only letters, digits and _-.:");
    }
  }
  return id;
}

std::string read_token(JsonReader& r, std::string_view key) {
  const std::string token = r.string(key);
  bool ok = token.size() == kTokenLength;
  for (char c : token) ok = ok && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
  if (!ok) {
    throw InputError(r.field(key),
                     "must be " + std::to_string(kTokenLength) + " lower-case hex digits");
  }
  return token;
}

std::string read_text(JsonReader& r, std::string_view key, bool required) {
  std::string text = required ? r.string(key) : r.string_or(key, "");
  if (text.size() > kMaxTextLength) {
    throw InputError(r.field(key), "is " + std::to_string(text.size()) + " characters, at most " +
                                       std::to_string(kMaxTextLength) + " allowed");
  }
  return text;
}

std::int64_t read_integer(JsonReader& r, std::string_view key, std::int64_t lo, std::int64_t hi) {
  const long long v = r.integer(key);
  if (v < lo || v > hi) {
    throw InputError(r.field(key), std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                                       std::to_string(hi) + "]");
  }
  return v;
}

constexpr std::int64_t kMaxCount = std::int64_t{1} << 53;

double read_non_negative(JsonReader& r, std::string_view key) {
  const double v = r.number(key);
  require_non_negative(r.field(key), v);
  return v;
}

bool read_bool(JsonReader& r, std::string_view key) {
  const auto& v = r.value(key);
  if (!v.is_boolean()) throw InputError(r.field(key), "must be true or false, got " + v.dump());
  return v.get<bool>();
}

std::vector<double> read_coefficients(const json& v, const std::string& field) {
  if (!v.is_array()) throw InputError(field, std::string("must be an array, got ") + v.type_name());
  // An empty set is the case's own curves (sim::evaluate's convention): how a point whose
  // curves differ per transition travels, written into the case itself.
  if (v.size() > kMaxCoefficients) {
    throw InputError(field, "must hold 0.." + std::to_string(kMaxCoefficients) +
                                " coefficients, got " + std::to_string(v.size()));
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string name = field + "[" + std::to_string(i) + "]";
    if (!v[i].is_number())
      throw InputError(name, std::string("must be a number, got ") + v[i].dump());
    out.push_back(v[i].get<double>());
    require_finite(name, out.back());
  }
  return out;
}

bool is_qf_name(const std::string& key) {
  return key.size() == 3 && key.starts_with("QF") && key[2] >= '1' && key[2] <= '9';
}

Bound read_bound(JsonReader r) {
  Bound b;
  b.value = r.string("value");
  if (!is_qf_name(b.value)) {
    throw InputError(r.field("value"),
                     "must be one of QF1..QF9, got '" + b.value.substr(0, 16) + "'");
  }
  b.above = r.number("above");
  require_finite(r.field("above"), b.above);
  require_non_negative(r.field("above"), b.above);
  r.finish();
  return b;
}

NamedValues read_named_values(const json& v, const std::string& field, bool qf_keys) {
  if (!v.is_object())
    throw InputError(field, std::string("must be an object, got ") + v.type_name());
  if (v.size() > kMaxNamedValues) {
    throw InputError(field, "holds " + std::to_string(v.size()) + " entries, at most " +
                                std::to_string(kMaxNamedValues) + " allowed");
  }
  NamedValues out;
  for (auto it = v.begin(); it != v.end(); ++it) {
    const std::string& key = it.key();
    const std::string name = field + "." + key;
    bool ok = !key.empty() && key.size() <= kMaxIdLength;
    for (char c : key) ok = ok && is_identifier_char(c);
    if (!ok) throw InputError(name, "key must be 1..64 letters, digits or _");
    if (qf_keys && !is_qf_name(key)) {
      throw InputError(name, "key must be one of QF1..QF9");
    }
    if (!it->is_number())
      throw InputError(name, std::string("must be a number, got ") + it->dump());
    const double x = it->get<double>();
    require_finite(name, x);
    out.emplace(key, x);
  }
  return out;
}

Outcome read_outcome(JsonReader r) {
  Outcome o;
  const std::string status = r.string("status");
  const auto parsed = sim::run_status_from_string(status);
  if (!parsed) {
    throw InputError(r.field("status"), "'" + status +
                                            "' is not one of ok, derailed, solver_failed, "
                                            "timeout, invalid_input, worker_failed");
  }
  o.status = *parsed;
  o.qf = read_named_values(r.value("qf"), r.field("qf"), true);
  o.criteria = read_named_values(r.value("criteria"), r.field("criteria"), false);
  o.solver = read_named_values(r.value("solver"), r.field("solver"), false);
  o.message = read_text(r, "message", false);
  r.finish();
  return o;
}

std::vector<SweepAxis> read_sweep(const json& v, const std::string& field) {
  if (!v.is_array() || v.empty() || v.size() > kMaxCoefficients) {
    throw InputError(field, "must be an array of 1.." + std::to_string(kMaxCoefficients) +
                                " axes (one per coefficient)");
  }
  std::vector<SweepAxis> axes;
  double points = 1.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    JsonReader a(v[i], field + "[" + std::to_string(i) + "]");
    SweepAxis axis;
    axis.from = a.number("from");
    axis.to = a.number("to");
    axis.count = read_integer(a, "count", 1, static_cast<std::int64_t>(kMaxJobsPerCampaign));
    a.finish();
    if (axis.count == 1 && axis.to != axis.from) {
      throw InputError(a.field("to"), "must equal 'from' when count is 1");
    }
    axes.push_back(axis);
    points *= static_cast<double>(axis.count);
  }
  if (points > static_cast<double>(kMaxJobsPerCampaign)) {
    throw InputError(field, "has " + std::to_string(static_cast<long long>(points)) +
                                " points, at most " + std::to_string(kMaxJobsPerCampaign) +
                                " allowed");
  }
  return axes;
}

/// Deepest nesting of arrays and objects outside strings. Counting only: the text may be
/// any bytes, and what is not JSON is left for the parser to refuse.
int nesting_depth(std::string_view bytes) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxNestingDepth) return deepest;  // no need to read further
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

/// Error texts echo parts of the message: printable ASCII only, within an error's text limit.
constexpr std::size_t kErrorBytes = 1000;

/// One of `allowed` (a closed set of words), else InputError naming the field.
std::string read_word(JsonReader& r, std::string_view key,
                      std::initializer_list<std::string_view> allowed) {
  const std::string v = r.string(key);
  std::string list;
  for (auto a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw InputError(r.field(key), "'" + v + "' is not one of " + list);
}

/// A finite number array of at most `most` entries.
std::vector<double> read_numbers(const json& v, const std::string& field, std::size_t most) {
  if (!v.is_array() || v.size() > most) {
    throw InputError(field, "must be an array of at most " + std::to_string(most) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string name = field + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) throw InputError(name, "must be a number, got " + v[i].dump());
    out.push_back(v[i].get<double>());
    require_finite(name, out.back());
  }
  return out;
}

ProgressReport read_progress(JsonReader& r) {
  ProgressReport m;
  m.study = read_id(r, "study");
  m.label = read_text(r, "label", true);
  m.kind = read_word(r, "kind", {"optimise", "sweep"});
  m.objective = read_text(r, "objective", true);
  if (m.objective.size() > kMaxIdLength) {
    throw InputError(r.field("objective"), "must have at most 64 characters");
  }
  m.budget = read_integer(r, "budget", 0, kMaxCount);
  m.state = read_word(r, "state", {"running", "done", "failed"});
  const auto& points = r.value("points");
  const std::string field = r.field("points");
  if (!points.is_array() || points.size() > kMaxProgressPoints) {
    throw InputError(field, "must be an array of at most " + std::to_string(kMaxProgressPoints) +
                                " [evaluation, objective, ok] points");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string name = field + "[" + std::to_string(i) + "]";
    const auto& p = points[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number_integer() || !p[1].is_number() ||
        !p[2].is_boolean()) {
      throw InputError(name, "must be [evaluation (integer), objective (number), ok (boolean)]");
    }
    ProgressPoint point{p[0].get<std::int64_t>(), p[1].get<double>(), p[2].get<bool>()};
    if (point.evaluation < 1 || point.evaluation > kMaxCount) {
      throw InputError(name + "[0]", std::to_string(point.evaluation) + " is outside [1, 2^53]");
    }
    require_finite(name + "[1]", point.objective);
    m.points.push_back(point);
  }
  if (r.has("best")) {
    JsonReader best = r.object("best");
    m.best_objective = best.number("objective");
    require_finite(best.field("objective"), *m.best_objective);
    m.best_coefficients = read_coefficients(best.value("coefficients"), best.field("coefficients"));
    const auto& names = best.value("coefficient_names");
    if (!names.is_array() || names.size() > kMaxCoefficients) {
      throw InputError(best.field("coefficient_names"), "must be an array of at most 64 names");
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string name = best.field("coefficient_names") + "[" + std::to_string(i) + "]";
      bool ok = names[i].is_string();
      const std::string text = ok ? names[i].get<std::string>() : "";
      ok = ok && !text.empty() && text.size() <= kMaxIdLength;
      for (char c : text) ok = ok && (is_identifier_char(c) || c == '.');
      if (!ok) throw InputError(name, "must be 1..64 letters, digits, _ or .");
      m.coefficient_names.push_back(text);
    }
    best.finish();
  }
  if (r.has("best_shape")) {
    JsonReader shape = r.object("best_shape");
    const auto l = read_numbers(shape.value("l_m"), shape.field("l_m"), kMaxShapeSamples);
    const auto k = read_numbers(shape.value("k_1pm"), shape.field("k_1pm"), kMaxShapeSamples);
    const auto h = read_numbers(shape.value("h_m"), shape.field("h_m"), kMaxShapeSamples);
    if (k.size() != l.size() || h.size() != l.size()) {
      throw InputError(shape.field("l_m"), "l_m, k_1pm and h_m must have the same length");
    }
    for (std::size_t i = 0; i < l.size(); ++i) m.best_shape.push_back({l[i], k[i], h[i]});
    shape.finish();
  }
  return m;
}

Message read_body(std::string_view type, JsonReader& r) {
  if (type == type::kJob) {
    Job m;
    m.job_id = read_id(r, "job_id");
    m.token = read_token(r, "token");
    m.case_hash = r.string("case_hash");
    if (!is_case_hash(m.case_hash)) {
      throw InputError(r.field("case_hash"), "must be 64 lower-case hex digits (SHA-256)");
    }
    if (r.has("case")) {
      m.case_content = r.value("case");
      if (!m.case_content->is_object()) throw InputError(r.field("case"), "must be an object");
      if (case_hash(*m.case_content) != m.case_hash) {
        throw InputError(r.field("case_hash"), "does not match the hash of 'case'");
      }
    }
    m.coefficients = read_coefficients(r.value("coefficients"), r.field("coefficients"));
    if (r.has("bound")) m.bound = read_bound(r.object("bound"));
    return m;
  }
  if (type == type::kResult) {
    Result m;
    m.job_id = read_id(r, "job_id");
    m.token = read_token(r, "token");
    m.outcome = read_outcome(r.object("outcome"));
    m.worker_id = read_id(r, "worker_id");
    m.evaluate_s = read_non_negative(r, "evaluate_s");
    return m;
  }
  if (type == type::kReady) {
    Ready m;
    m.worker_id = read_id(r, "worker_id");
    m.slots = static_cast<int>(read_integer(r, "slots", 1, kMaxSlots));
    m.model_version = read_text(r, "model_version", true);
    m.host = read_text(r, "host", true);
    m.pid = read_integer(r, "pid", 0, kMaxCount);
    return m;
  }
  if (type == type::kHeartbeat) {
    Heartbeat m;
    m.sender_id = read_id(r, "sender_id");
    const auto& running = r.value("running");
    if (!running.is_array() || running.size() > kMaxHeartbeatJobs) {
      throw InputError(r.field("running"), "must be an array of at most " +
                                               std::to_string(kMaxHeartbeatJobs) + " job ids");
    }
    for (std::size_t i = 0; i < running.size(); ++i) {
      JsonReader item(running[i], r.field("running") + "[" + std::to_string(i) + "]");
      HeldJob held;
      held.job_id = read_id(item, "job_id");
      held.token = read_token(item, "token");
      item.finish();
      m.running.push_back(std::move(held));
    }
    if (r.has("last_job")) m.last_job = read_id(r, "last_job");
    return m;
  }
  if (type == type::kError) {
    Error m;
    m.code = read_id(r, "code");
    m.message = read_text(r, "message", true);
    return m;
  }
  if (type == type::kSubmit) {
    SubmitRequest m;
    m.case_content = r.value("case");
    if (!m.case_content.is_object()) throw InputError(r.field("case"), "must be an object");
    if (r.has("idempotency_key")) m.idempotency_key = read_id(r, "idempotency_key");
    if (r.has("priority")) {
      m.priority = static_cast<int>(read_integer(r, "priority", -kMaxPriority, kMaxPriority));
    }
    if (r.has("bound")) m.bound = read_bound(r.object("bound"));
    const bool has_sets = r.has("coefficient_sets");
    const bool has_sweep = r.has("sweep");
    if (has_sets == has_sweep) {
      throw InputError(r.field("coefficient_sets"),
                       "give exactly one of 'coefficient_sets' and 'sweep'");
    }
    if (has_sweep) {
      m.sweep = read_sweep(r.value("sweep"), r.field("sweep"));
    } else {
      const auto& sets = r.value("coefficient_sets");
      const std::string field = r.field("coefficient_sets");
      if (!sets.is_array() || sets.empty() || sets.size() > kMaxJobsPerCampaign) {
        throw InputError(field, "must be an array of 1.." + std::to_string(kMaxJobsPerCampaign) +
                                    " coefficient sets");
      }
      for (std::size_t i = 0; i < sets.size(); ++i) {
        m.coefficient_sets.push_back(
            read_coefficients(sets[i], field + "[" + std::to_string(i) + "]"));
        if (m.coefficient_sets.back().size() != m.coefficient_sets.front().size()) {
          throw InputError(field + "[" + std::to_string(i) + "]",
                           "has " + std::to_string(m.coefficient_sets.back().size()) +
                               " coefficients, the first set has " +
                               std::to_string(m.coefficient_sets.front().size()));
        }
      }
    }
    if (r.has("bounds")) {
      const std::string field = r.field("bounds");
      if (m.bound) throw InputError(field, "give at most one of 'bound' and 'bounds'");
      if (has_sweep) throw InputError(field, "is for 'coefficient_sets', not a 'sweep'");
      const auto& list = r.value("bounds");
      if (!list.is_array() || list.size() != m.coefficient_sets.size()) {
        throw InputError(field, "must be an array of one bound (or null) per coefficient set (" +
                                    std::to_string(m.coefficient_sets.size()) + ")");
      }
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string name = field + "[" + std::to_string(i) + "]";
        if (list[i].is_null()) {
          m.bounds.emplace_back();
        } else if (list[i].is_object()) {
          m.bounds.push_back(read_bound(JsonReader(list[i], name)));
        } else {
          throw InputError(
              name, std::string("must be a bound object or null, got ") + list[i].type_name());
        }
      }
    }
    return m;
  }
  if (type == type::kSubmitReply) {
    SubmitReply m;
    m.campaign = read_integer(r, "campaign", 1, kMaxCount);
    m.jobs = read_integer(r, "jobs", 0, kMaxCount);
    m.from_store = read_integer(r, "from_store", 0, kMaxCount);
    m.case_hash = r.string("case_hash");
    if (!is_case_hash(m.case_hash)) throw InputError(r.field("case_hash"), "must be a SHA-256 hex");
    return m;
  }
  if (type == type::kStatus) return StatusRequest{read_integer(r, "campaign", 0, kMaxCount)};
  if (type == type::kCancel) return CancelRequest{read_integer(r, "campaign", 1, kMaxCount)};
  if (type == type::kStatusReply) {
    StatusReply m;
    m.campaign = read_integer(r, "campaign", 0, kMaxCount);
    m.total = read_integer(r, "total", 0, kMaxCount);
    m.done = read_integer(r, "done", 0, kMaxCount);
    m.queued = read_integer(r, "queued", 0, kMaxCount);
    m.running = read_integer(r, "running", 0, kMaxCount);
    m.cancelled = read_integer(r, "cancelled", 0, kMaxCount);
    m.workers = read_integer(r, "workers", 0, kMaxCount);
    m.refused = read_integer(r, "refused", 0, kMaxCount);
    m.dropped_results = read_integer(r, "dropped_results", 0, kMaxCount);
    m.dropped_claims = read_integer(r, "dropped_claims", 0, kMaxCount);
    m.dropped_sends = read_integer(r, "dropped_sends", 0, kMaxCount);
    m.expired_jobs = read_integer(r, "expired_jobs", 0, kMaxCount);
    m.dispatched = read_integer(r, "dispatched", 0, kMaxCount);
    m.commits = read_integer(r, "commits", 0, kMaxCount);
    m.committed = read_integer(r, "committed", 0, kMaxCount);
    m.dispatch_p50_us = read_integer(r, "dispatch_p50_us", 0, kMaxCount);
    m.dispatch_p99_us = read_integer(r, "dispatch_p99_us", 0, kMaxCount);
    m.queue_wait_p50_us = read_integer(r, "queue_wait_p50_us", 0, kMaxCount);
    m.queue_wait_p99_us = read_integer(r, "queue_wait_p99_us", 0, kMaxCount);
    if (r.has("held_requests")) m.held_requests = read_integer(r, "held_requests", 0, kMaxCount);
    return m;
  }
  if (type == type::kResults) {
    ResultsRequest m;
    m.campaign = read_integer(r, "campaign", 1, kMaxCount);
    m.after_seq = read_integer(r, "after_seq", 0, kMaxCount);
    if (r.has("wait_s")) {
      m.wait_s = r.number("wait_s");
      require_in_range(r.field("wait_s"), m.wait_s, 0.0, kMaxResultsWaitS);
    }
    return m;
  }
  if (type == type::kResultsReply) {
    ResultsReply m;
    m.campaign = read_integer(r, "campaign", 1, kMaxCount);
    const auto& list = r.value("results");
    if (!list.is_array()) throw InputError(r.field("results"), "must be an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      JsonReader item(list[i], r.field("results") + "[" + std::to_string(i) + "]");
      CampaignResult c;
      c.index = read_integer(item, "index", 0, kMaxCount);
      c.coefficients = read_coefficients(item.value("coefficients"), item.field("coefficients"));
      c.outcome = read_outcome(item.object("outcome"));
      c.worker_id = read_text(item, "worker_id", true);
      c.evaluate_s = read_non_negative(item, "evaluate_s");
      c.from_store = read_bool(item, "from_store");
      c.seq = read_integer(item, "seq", 0, kMaxCount);
      item.finish();
      m.results.push_back(std::move(c));
    }
    m.next_seq = read_integer(r, "next_seq", 0, kMaxCount);
    m.complete = read_bool(r, "complete");
    return m;
  }
  if (type == type::kCancelReply) {
    CancelReply m;
    m.campaign = read_integer(r, "campaign", 1, kMaxCount);
    m.cancelled = read_integer(r, "cancelled", 0, kMaxCount);
    return m;
  }
  if (type == type::kProgress) return read_progress(r);
  if (type == type::kProgressReply) return ProgressReply{read_id(r, "study")};
  throw InputError(r.field("type"), "'" + std::string(type) + "' is not a message type");
}

}  // namespace

std::string encode_outcome(const Outcome& outcome) {
  return outcome_json(outcome).dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

/// A results reply built as text, so that outcomes the store keeps encoded are copied, not
/// parsed and encoded again (the coordinator's loop answers many of these). The same keys and
/// number formatting as the json encoder's.
std::string encode_results_reply(const ResultsReply& m) {
  auto dump = [](const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); };
  std::string out = "{\"campaign\":" + std::to_string(m.campaign) +
                    ",\"complete\":" + (m.complete ? "true" : "false") +
                    ",\"next_seq\":" + std::to_string(m.next_seq) +
                    ",\"protocol\":" + std::to_string(kProtocolVersion) + ",\"results\":[";
  for (std::size_t i = 0; i < m.results.size(); ++i) {
    const CampaignResult& r = m.results[i];
    if (i > 0) out += ',';
    out += "{\"coefficients\":" + dump(r.coefficients) + ",\"evaluate_s\":" + dump(r.evaluate_s) +
           ",\"from_store\":" + (r.from_store ? "true" : "false") +
           ",\"index\":" + std::to_string(r.index) + ",\"outcome\":";
    out += r.encoded_outcome.empty() ? encode_outcome(r.outcome) : r.encoded_outcome;
    out += ",\"seq\":" + std::to_string(r.seq) + ",\"worker_id\":" + dump(r.worker_id) + '}';
  }
  out += "],\"type\":\"" + std::string(type::kResultsReply) + "\"}";
  return out;
}

}  // namespace

std::string encode(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, ResultsReply>) {
          return encode_results_reply(m);
        } else {
          json j = body(m);
          j["protocol"] = kProtocolVersion;
          j["type"] = std::string(name_of<std::decay_t<decltype(m)>>());
          // Every string we send was decoded (valid UTF-8) or built by us; a byte that is not
          // valid UTF-8 all the same must cost a replacement character, not the process.
          return j.dump(-1, ' ', false, json::error_handler_t::replace);
        }
      },
      message);
}

std::string_view type_name(const Message& message) {
  return std::visit([](const auto& m) { return name_of<std::decay_t<decltype(m)>>(); }, message);
}

Message decode(std::string_view bytes) {
  if (bytes.size() > kMaxMessageBytes) {
    throw ProtocolError(std::string(error_code::kOversized),
                        "message of " + std::to_string(bytes.size()) + " bytes, at most " +
                            std::to_string(kMaxMessageBytes) + " allowed");
  }
  if (const auto depth = nesting_depth(bytes); depth > kMaxNestingDepth) {
    throw ProtocolError(
        std::string(error_code::kTooDeep),
        "arrays and objects nested more than " + std::to_string(kMaxNestingDepth) + " deep");
  }
  json j;
  try {
    j = json::parse(bytes);
  } catch (const json::out_of_range& e) {
    // A number beyond the range of a double (1e400).
    throw ProtocolError(std::string(error_code::kInvalid),
                        printable(std::string("number out of range: ") + e.what(), kErrorBytes));
  } catch (const json::exception& e) {
    throw ProtocolError(std::string(error_code::kBadJson),
                        printable(std::string("not JSON: ") + e.what(), kErrorBytes));
  }
  try {
    JsonReader r(j, "");
    const auto& version = r.value("protocol");
    if (!version.is_number_integer() || version.get<long long>() != kProtocolVersion) {
      throw ProtocolError(std::string(error_code::kBadVersion),
                          "protocol: " + version.dump() + " is not the supported version " +
                              std::to_string(kProtocolVersion));
    }
    const std::string type = r.string("type");
    Message m = read_body(type, r);
    r.finish();
    return m;
  } catch (const InputError& e) {
    throw ProtocolError(std::string(error_code::kInvalid), printable(e.what(), kErrorBytes));
  } catch (const ProtocolError& e) {
    throw ProtocolError(e.code(), printable(e.what(), kErrorBytes));
  } catch (const json::exception& e) {
    throw ProtocolError(std::string(error_code::kInvalid), printable(e.what(), kErrorBytes));
  }
}

std::vector<std::vector<double>> expand_sweep(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<double>> points(1);
  for (const auto& axis : axes) {
    std::vector<std::vector<double>> next;
    next.reserve(points.size() * static_cast<std::size_t>(axis.count));
    for (const auto& p : points) {
      for (std::int64_t i = 0; i < axis.count; ++i) {
        // Endpoints exact: the last value is `to` itself, not from + (count-1)*step.
        const double t = axis.count == 1 ? 0.0 : static_cast<double>(i) / (axis.count - 1);
        const double v = i == axis.count - 1 ? axis.to : axis.from + t * (axis.to - axis.from);
        auto q = p;
        q.push_back(axis.count == 1 ? axis.from : v);
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  return points;
}

}  // namespace tcopt::proto
