#include "client/submission_parts.h"

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "common/util/input_error.h"
#include "proto/codec.h"

namespace tcopt::coordinator {
namespace {

/// Room kept in each message beyond the measured sizes: the part's numbers ("parts", "part",
/// "campaign" up to 2^53), and the separators of a few more fields.
constexpr std::size_t kHeadroomBytes = 256;

/// Bytes set `i` adds to a message: its JSON, a comma, and its entry of `bounds`.
std::size_t set_bytes(const proto::SubmitRequest& r, std::size_t i) {
  std::size_t n = nlohmann::json(r.coefficient_sets[i]).dump().size() + 1;
  if (!r.bounds.empty()) {
    const auto& b = r.bounds[i];
    n += (b ? nlohmann::json{{"value", b->value}, {"above", b->above}}.dump().size() : 4) + 1;
  }
  return n;
}

template <class T>
std::vector<T> slice(const std::vector<T>& v, std::size_t begin, std::size_t end) {
  if (v.empty()) return {};
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(begin),
                        v.begin() + static_cast<std::ptrdiff_t>(end));
}

}  // namespace

std::vector<std::variant<proto::SubmitRequest, proto::SubmitPart>> split_submission(
    const proto::SubmitRequest& request, std::size_t max_bytes) {
  if (!request.sweep.empty() || proto::encode(request).size() <= max_bytes) return {request};
  if (request.idempotency_key.empty()) {
    throw std::invalid_argument("split_submission: a submission in parts needs a key");
  }
  // Refused here, not after the first parts made a campaign that could never be complete.
  if (request.coefficient_sets.size() > proto::kMaxJobsPerCampaign) {
    throw InputError("coefficient_sets",
                     std::to_string(request.coefficient_sets.size()) + " sets, at most " +
                         std::to_string(proto::kMaxJobsPerCampaign) + " allowed in one campaign");
  }
  // The fixed part of each message, measured with no sets: the first carries the case.
  proto::SubmitRequest empty_first = request;
  empty_first.coefficient_sets.clear();
  empty_first.bounds.clear();
  proto::SubmitPart empty_part;
  empty_part.idempotency_key = request.idempotency_key;
  empty_part.priority = request.priority;
  empty_part.bound = request.bound;
  const std::size_t first_fixed = proto::encode(empty_first).size() + kHeadroomBytes;
  const std::size_t part_fixed = proto::encode(empty_part).size() + kHeadroomBytes;
  // Ranges of sets [begin, end), greedily filled.
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  std::size_t begin = 0;
  std::size_t used = first_fixed;
  for (std::size_t i = 0; i < request.coefficient_sets.size(); ++i) {
    const std::size_t n = set_bytes(request, i);
    const std::size_t fixed = ranges.empty() ? first_fixed : part_fixed;
    if (fixed + n > max_bytes) {
      throw InputError("coefficient_sets[" + std::to_string(i) + "]",
                       "with the case (" + std::to_string(first_fixed) +
                           " bytes) it does not fit in one message of at most " +
                           std::to_string(max_bytes) + " bytes");
    }
    if (used + n > max_bytes) {
      ranges.emplace_back(begin, i);
      begin = i;
      used = part_fixed;
    }
    used += n;
  }
  ranges.emplace_back(begin, request.coefficient_sets.size());
  if (ranges.size() > static_cast<std::size_t>(proto::kMaxSubmitParts)) {
    throw InputError("coefficient_sets", "the submission needs " + std::to_string(ranges.size()) +
                                             " messages, at most " +
                                             std::to_string(proto::kMaxSubmitParts) + " allowed");
  }
  std::vector<std::variant<proto::SubmitRequest, proto::SubmitPart>> messages;
  proto::SubmitRequest first = request;
  first.coefficient_sets = slice(request.coefficient_sets, ranges[0].first, ranges[0].second);
  first.bounds = slice(request.bounds, ranges[0].first, ranges[0].second);
  first.parts = static_cast<std::int64_t>(ranges.size());
  messages.emplace_back(std::move(first));
  for (std::size_t k = 1; k < ranges.size(); ++k) {
    proto::SubmitPart part = empty_part;
    part.part = static_cast<std::int64_t>(k);
    part.coefficient_sets = slice(request.coefficient_sets, ranges[k].first, ranges[k].second);
    part.bounds = slice(request.bounds, ranges[k].first, ranges[k].second);
    messages.emplace_back(std::move(part));
  }
  return messages;
}

}  // namespace tcopt::coordinator
