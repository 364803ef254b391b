#pragma once
// A submission too large for one message (proto::kMaxMessageBytes) split into the messages of
// a submission in parts (docs/protocol.md, "Large submissions"): the first a SubmitRequest
// with `parts`, the rest SubmitParts, each under the limit, the sets in their order.

#include <cstddef>
#include <variant>
#include <vector>

#include "proto/messages.h"
#include "proto/protocol.h"

namespace tcopt::coordinator {

/// The messages that carry `request`: the request itself when it encodes within `max_bytes`
/// (or is a sweep, which is never split), otherwise a first SubmitRequest (parts = N) and
/// SubmitParts 1..N-1 whose `campaign` the caller fills in from the first reply. Each encodes
/// within `max_bytes`. Precondition: `request` has an idempotency key. Throws an InputError
/// naming coefficient_sets when one set (with the case) cannot fit, when more than
/// proto::kMaxSubmitParts messages would be needed, or for more than
/// proto::kMaxJobsPerCampaign sets.
std::vector<std::variant<proto::SubmitRequest, proto::SubmitPart>> split_submission(
    const proto::SubmitRequest& request, std::size_t max_bytes = proto::kMaxMessageBytes);

}  // namespace tcopt::coordinator
