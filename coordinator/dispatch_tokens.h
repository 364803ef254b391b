#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace tcopt::coordinator {

/// Tokens the coordinator gives each dispatch of a job, which the worker must echo with its
/// result and in its heartbeats. A token is a fresh random nonce and a keyed BLAKE2b MAC of
/// (nonce, job id) under the store's secret: unguessable by a peer that was not sent the
/// job, and checkable without any record of the dispatch, so results and claims of jobs
/// dispatched before a coordinator restart are still recognised as genuine.
class DispatchTokens {
 public:
  /// `secret_hex`: 64 hex digits (CampaignStore::dispatch_secret()).
  explicit DispatchTokens(const std::string& secret_hex);

  /// A new token for one dispatch of `job_id` (proto::kTokenLength hex digits).
  std::string issue(std::string_view job_id);

  /// True when `token` was issued by this secret for `job_id`.
  bool genuine(std::string_view job_id, std::string_view token) const;

 private:
  std::string mac_hex(std::string_view nonce_hex, std::string_view job_id) const;
  unsigned char key_[32];
  /// Random bytes for the nonces, drawn from the system's CSPRNG 4 KiB at a time rather than
  /// one system call per dispatch; each byte is used once.
  std::array<unsigned char, 4096> pool_{};
  std::size_t pool_used_ = sizeof pool_;
};

}  // namespace tcopt::coordinator
