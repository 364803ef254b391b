// One coordinator per store (issue 33 item 2): a second is refused at start with the first one
// named, and a SIGKILLed coordinator's lock does not block its restart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "coordinator/campaign_store.h"
#include "coordinator/sqlite_statement.h"
#include "coordinator/store_lock.h"
#include "tests/service/service_fixture.h"

namespace tcopt::coordinator {
namespace {

using test_support::fresh_dir;
using testing::HasSubstr;

std::string refusal(const std::filesystem::path& dir) {
  try {
    CampaignStore second(dir, "m1");
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST(StoreLock, ASecondStoreOnTheSameDirectoryIsRefusedNamingTheFirst) {
  const auto dir = fresh_dir("store_lock_second");
  {
    CampaignStore first(dir, "m1");
    const std::string why = refusal(dir);
    EXPECT_THAT(why, HasSubstr("is in use by another coordinator"));
    EXPECT_THAT(why, HasSubstr("pid " + std::to_string(getpid()) + " on host "));
  }
  // Closed: the next one opens, and so does one after a holder's file was left behind.
  EXPECT_EQ(refusal(dir), "");
  EXPECT_TRUE(std::filesystem::exists(StoreLock::file(dir)));
  EXPECT_EQ(refusal(dir), "");
}

TEST(StoreLock, ALockFileThatCannotBeOpenedIsAClearError) {
  // A directory in its place: not writable as a file, for root too.
  const auto dir = fresh_dir("store_lock_unwritable");
  std::filesystem::create_directories(StoreLock::file(dir));
  const std::string why = refusal(dir);
  EXPECT_THAT(why, HasSubstr("cannot open its lock file " + StoreLock::file(dir).string()));
  EXPECT_THAT(why, HasSubstr("directory"));
}

/// Whether `service`'s coordinator answers a status request within 20 s.
bool answers(test_support::ServiceUnderTest& service) {
  return test_support::wait_until(
      [&] {
        try {
          service.client(0.5)->status(0);
          return true;
        } catch (const std::exception&) {
          return false;
        }
      },
      20.0);
}

TEST(StoreLock, ASecondCoordinatorExitsNamingTheFirstAndASigkilledOneRestarts) {
  test_support::ServiceUnderTest first("store_lock_coordinators");
  first.start_coordinator();
  ASSERT_TRUE(answers(first));
  // Another coordinator on other sockets and the same store.
  const auto dir = first.dir();
  ChildProcess second(
      {TCOPT_BINARY, "coordinator", "--bind", "ipc://" + (dir / "w2.sock").string(), "--api",
       "ipc://" + (dir / "a2.sock").string(), "--store", (dir / "store").string()},
      (dir / "second.log").string());
  const auto exit_code = second.wait_for_exit(60.0);
  ASSERT_TRUE(exit_code.has_value()) << "the second coordinator kept running";
  EXPECT_NE(*exit_code, 0);
  const std::string log = test_support::read_text(dir / "second.log");
  EXPECT_THAT(log, HasSubstr("is in use by another coordinator (pid " +
                             std::to_string(first.coordinator().pid())));

  // SIGKILL: no clean-up ran, the lock file is left behind, and a restart opens the store.
  first.coordinator().kill_now();
  first.coordinator().wait_for_exit(30.0);
  first.start_coordinator();
  EXPECT_TRUE(answers(first)) << test_support::read_text(first.coordinator_log());
}

}  // namespace
}  // namespace tcopt::coordinator
