// Dispatch tokens: fresh for every dispatch (their nonces come from a pool refilled from the
// system's CSPRNG), genuine only for the job and secret they were issued for.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "coordinator/dispatch_tokens.h"
#include "proto/protocol.h"

namespace tcopt::coordinator {
namespace {

const std::string kSecret(64, 'a');

TEST(DispatchTokens, EveryTokenIsFreshAndGenuineOnlyForItsJob) {
  DispatchTokens tokens(kSecret);
  DispatchTokens other(std::string(64, 'b'));
  std::set<std::string> seen, nonces;
  // 1000 dispatches: several refills of the 4 KiB nonce pool (256 nonces each).
  for (int i = 0; i < 1000; ++i) {
    const std::string job = "j" + std::to_string(i);
    const std::string token = tokens.issue(job);
    ASSERT_EQ(token.size(), proto::kTokenLength);
    EXPECT_TRUE(seen.insert(token).second) << "token issued twice";
    EXPECT_TRUE(nonces.insert(token.substr(0, 32)).second) << "nonce used twice";
    EXPECT_TRUE(tokens.genuine(job, token));
    EXPECT_FALSE(tokens.genuine("j" + std::to_string(i + 1), token));
    EXPECT_FALSE(other.genuine(job, token));
    std::string forged = token;
    forged[0] = forged[0] == '0' ? '1' : '0';
    EXPECT_FALSE(tokens.genuine(job, forged));
  }
  // A second issuer on the same secret (a restarted coordinator) recognises them.
  DispatchTokens restarted(kSecret);
  EXPECT_TRUE(restarted.genuine("j7", tokens.issue("j7")));
}

}  // namespace
}  // namespace tcopt::coordinator
