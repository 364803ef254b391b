#pragma once
// What `tcopt submit`, `tcopt status`, `tcopt cancel` and `tcopt results` do against a running
// coordinator.

#include <cstdint>
#include <iosfwd>
#include <string>

#include "client/connection.h"

namespace tcopt::coordinator {

/// The coordinator and how long each request may wait for its reply.
struct QueryOptions {
  ConnectionOptions connection;
  double request_timeout_s = 10.0;  // seconds to wait for each reply, in [0.01, 3600]
};

struct SubmitOptions {
  std::string case_file;
  std::string grid;  // grid spec (sweep_request)
  std::string sets;  // JSON file with an array of coefficient sets
  QueryOptions query;
};

/// Submits the case with its sets (or grid) as one campaign; prints the reply (the campaign
/// id) as JSON on `out`. Returns the exit code (0).
int submit_campaign(const SubmitOptions& options, std::ostream& out);

/// Prints campaign `campaign`'s job counts as JSON on `out` (0: the whole service and its
/// workers). Returns the exit code (0).
int print_status(std::int64_t campaign, const QueryOptions& options, std::ostream& out);

/// Sends cancel for campaign `campaign` (its queued jobs; those running complete) and prints
/// the reply as JSON. Returns the exit code (0).
int cancel_campaign(std::int64_t campaign, const QueryOptions& options, std::ostream& out);

/// Throws InputError naming `option` unless `id` is in [1, 2^53], the wire's range of a
/// campaign's or hosted optimisation's id (docs/protocol.md): a command refuses it as bad input
/// (exit 2) before it connects, rather than sending what the coordinator refuses.
void require_wire_id(const std::string& option, std::int64_t id);

struct ResultsOptions {
  std::int64_t campaign = 0;
  std::string format = "json";  // json or csv
  std::string out;              // file; empty: stdout (json only)
  double wait_s = 0.0;          // wait up to this long for the campaign to complete, s
  QueryOptions query;
};

/// Fetches every result of the campaign (page by page, or waiting up to wait_s for it to
/// complete) and writes them as JSON (to `options.out` or `out`) or CSV. Returns the exit
/// code: 0, or 3 when the campaign is not complete yet. Throws InputError naming the option.
int export_results(const ResultsOptions& options, std::ostream& out);

}  // namespace tcopt::coordinator
