// Held results requests (coordinator/result_waiters.h): taken out by a change of their
// campaign or when their time is up, each exactly once and in the order they were parked,
// the earliest deadline known at once, the capacity kept. Checked against a plain list
// scanned in full on a few thousand random requests.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <list>
#include <random>
#include <set>
#include <string>

#include "coordinator/result_waiters.h"

namespace tcopt::coordinator {
namespace {

using Clock = ResultWaiters::Clock;
using std::chrono::milliseconds;

ResultWaiters::Waiter waiter(const std::string& name, std::int64_t campaign,
                             Clock::time_point until) {
  return {{name}, campaign, 0, until};
}

TEST(ResultWaiters, AChangeOrTheDeadlineTakesARequestOutOnce) {
  const Clock::time_point t0 = Clock::now();
  ResultWaiters w(8);
  EXPECT_FALSE(w.next_deadline());
  ASSERT_TRUE(w.park(waiter("a", 1, t0 + milliseconds(500))));
  ASSERT_TRUE(w.park(waiter("b", 2, t0 + milliseconds(100))));
  ASSERT_TRUE(w.park(waiter("c", 1, t0 + milliseconds(300))));
  EXPECT_EQ(w.size(), 3u);
  EXPECT_EQ(*w.next_deadline(), t0 + milliseconds(100));
  // Nothing changed, nothing due yet.
  EXPECT_TRUE(w.take_due({}, t0).empty());
  // Campaign 1 changed: a and c, in parking order.
  auto due = w.take_due({1}, t0);
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0].envelope.front(), "a");
  EXPECT_EQ(due[1].envelope.front(), "c");
  EXPECT_EQ(*w.next_deadline(), t0 + milliseconds(100));
  // b's time is up.
  due = w.take_due({7}, t0 + milliseconds(100));
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].envelope.front(), "b");
  EXPECT_EQ(w.size(), 0u);
  EXPECT_FALSE(w.next_deadline());
}

TEST(ResultWaiters, CapacityIsKept) {
  const Clock::time_point t0 = Clock::now();
  ResultWaiters w(2);
  EXPECT_TRUE(w.park(waiter("a", 1, t0)));
  EXPECT_TRUE(w.park(waiter("b", 1, t0)));
  EXPECT_FALSE(w.park(waiter("c", 1, t0)));
  EXPECT_EQ(w.size(), 2u);
  EXPECT_EQ(w.take_due({}, t0).size(), 2u);
  EXPECT_TRUE(w.park(waiter("d", 1, t0)));
}

TEST(ResultWaiters, AgreesWithAFullScanOnRandomRequests) {
  const Clock::time_point t0 = Clock::now();
  std::mt19937 random(12);
  std::uniform_int_distribution<int> campaign(1, 40), wait_ms(0, 2000), changes(0, 3);
  ResultWaiters w(4096);
  struct Plain {
    std::string name;
    std::int64_t campaign;
    Clock::time_point until;
  };
  std::list<Plain> plain;
  int next = 0;
  for (int turn = 0; turn < 400; ++turn) {
    const Clock::time_point now = t0 + milliseconds(5 * turn);
    for (int k = 0; k < 10; ++k) {
      const std::string name = std::to_string(next++);
      const std::int64_t c = campaign(random);
      const Clock::time_point until = now + milliseconds(wait_ms(random));
      ASSERT_TRUE(w.park(waiter(name, c, until)));
      plain.push_back({name, c, until});
    }
    std::set<std::int64_t> changed;
    for (int k = changes(random); k > 0; --k) changed.insert(campaign(random));
    std::vector<std::string> expected;
    for (auto it = plain.begin(); it != plain.end();) {
      if (changed.contains(it->campaign) || it->until <= now) {
        expected.push_back(it->name);
        it = plain.erase(it);
      } else {
        ++it;
      }
    }
    std::vector<std::string> got;
    for (const auto& d : w.take_due(changed, now)) got.push_back(d.envelope.front());
    ASSERT_EQ(got, expected) << "turn " << turn;
    ASSERT_EQ(w.size(), plain.size());
    if (plain.empty()) {
      EXPECT_FALSE(w.next_deadline());
    } else {
      const auto earliest =
          std::min_element(plain.begin(), plain.end(),
                           [](const Plain& a, const Plain& b) { return a.until < b.until; });
      ASSERT_EQ(*w.next_deadline(), earliest->until);
    }
  }
}

}  // namespace
}  // namespace tcopt::coordinator
