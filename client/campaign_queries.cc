#include "client/campaign_queries.h"

#include <fstream>
#include <ostream>
#include <vector>

#include "client/results_table.h"
#include "common/util/input_error.h"
#include "proto/codec.h"
#include "proto/protocol.h"

namespace tcopt::coordinator {

int submit_campaign(const SubmitOptions& o, std::ostream& out) {
  const proto::SubmitRequest request = sweep_request(o.case_file, o.grid, o.sets);
  const auto reply = connect(o.query.connection, o.query.request_timeout_s)->submit(request);
  out << proto::encode(reply) << '\n';
  return 0;
}

int print_status(std::int64_t campaign, const QueryOptions& o, std::ostream& out) {
  out << proto::encode(connect(o.connection, o.request_timeout_s)->status(campaign)) << '\n';
  return 0;
}

int cancel_campaign(std::int64_t campaign, const QueryOptions& o, std::ostream& out) {
  require_wire_id("campaign", campaign);
  out << proto::encode(connect(o.connection, o.request_timeout_s)->cancel(campaign)) << '\n';
  return 0;
}

void require_wire_id(const std::string& option, std::int64_t id) {
  // The integers a double holds exactly (proto's kMaxCount), so that any client reads ids
  // back unchanged.
  constexpr std::int64_t kMaxId = std::int64_t{1} << 53;
  if (id < 1 || id > kMaxId) {
    throw InputError(option,
                     std::to_string(id) + " is outside [1, " + std::to_string(kMaxId) + "]");
  }
}

int export_results(const ResultsOptions& o, std::ostream& out) {
  if (o.format != "json" && o.format != "csv") {
    throw InputError("--format", "'" + o.format + "' is not json or csv");
  }
  if (o.format == "csv" && o.out.empty())
    throw InputError("--out", "is required with --format csv");
  require_in_range("--wait-s", o.wait_s, 0.0, 1.0e6);
  auto client = connect(o.query.connection, o.query.request_timeout_s);
  std::vector<proto::CampaignResult> results;
  bool complete = false;
  if (o.wait_s > 0.0) {
    results = client->wait_for_results(o.campaign, o.wait_s);
    complete = true;
  } else {
    std::int64_t cursor = 0;
    for (;;) {
      auto page = client->results(o.campaign, cursor);
      cursor = page.next_seq;
      const bool more = page.results.size() >= proto::kMaxResultsPerReply;
      for (auto& r : page.results) results.push_back(std::move(r));
      complete = page.complete;
      if (!more) break;
    }
  }
  if (o.format == "csv") {
    write_results_csv(o.out, results);
  } else {
    const std::string text = nlohmann::json{
        {"campaign", o.campaign},
        {"complete", complete},
        {"results",
         results_json(results)}}.dump(1);
    if (o.out.empty()) {
      out << text << '\n';
    } else {
      std::ofstream(o.out) << text << '\n';
    }
  }
  return complete ? 0 : 3;
}

}  // namespace tcopt::coordinator
