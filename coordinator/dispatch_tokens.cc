#include "coordinator/dispatch_tokens.h"

#include <sodium.h>

#include <stdexcept>

#include "proto/printable.h"
#include "proto/protocol.h"

namespace tcopt::coordinator {
namespace {

constexpr std::size_t kNonceBytes = 16;
constexpr std::size_t kMacBytes = proto::kTokenLength / 2 - kNonceBytes;
static_assert(kMacBytes >= crypto_generichash_BYTES_MIN);

}  // namespace

DispatchTokens::DispatchTokens(const std::string& secret_hex) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium cannot be initialised");
  std::size_t length = 0;
  if (secret_hex.size() != 2 * sizeof key_ ||
      sodium_hex2bin(key_, sizeof key_, secret_hex.data(), secret_hex.size(), nullptr, &length,
                     nullptr) != 0 ||
      length != sizeof key_) {
    throw std::runtime_error("dispatch secret must be 64 hex digits");
  }
}

std::string DispatchTokens::mac_hex(std::string_view nonce_hex, std::string_view job_id) const {
  crypto_generichash_state state;
  crypto_generichash_init(&state, key_, sizeof key_, kMacBytes);
  crypto_generichash_update(&state, reinterpret_cast<const unsigned char*>(nonce_hex.data()),
                            nonce_hex.size());
  const unsigned char separator = 0;
  crypto_generichash_update(&state, &separator, 1);
  crypto_generichash_update(&state, reinterpret_cast<const unsigned char*>(job_id.data()),
                            job_id.size());
  unsigned char mac[kMacBytes];
  crypto_generichash_final(&state, mac, sizeof mac);
  return proto::hex(std::string_view(reinterpret_cast<const char*>(mac), sizeof mac));
}

std::string DispatchTokens::issue(std::string_view job_id) {
  static_assert(std::tuple_size_v<decltype(pool_)> % kNonceBytes == 0);
  if (pool_used_ + kNonceBytes > pool_.size()) {
    randombytes_buf(pool_.data(), pool_.size());
    pool_used_ = 0;
  }
  const unsigned char* nonce = pool_.data() + pool_used_;
  pool_used_ += kNonceBytes;
  const std::string nonce_hex =
      proto::hex(std::string_view(reinterpret_cast<const char*>(nonce), kNonceBytes));
  return nonce_hex + mac_hex(nonce_hex, job_id);
}

bool DispatchTokens::genuine(std::string_view job_id, std::string_view token) const {
  if (token.size() != proto::kTokenLength) return false;
  const std::string expected = mac_hex(token.substr(0, 2 * kNonceBytes), job_id);
  const std::string_view given = token.substr(2 * kNonceBytes);
  return sodium_memcmp(expected.data(), given.data(), expected.size()) == 0;
}

}  // namespace tcopt::coordinator
