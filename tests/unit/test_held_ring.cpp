// The bounded ring that holds a skill's results under handles: what it
// keeps, what it says of a handle that left it, and who waits for a new one.
#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "base/errors.hpp"
#include "base/held_ring.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

TEST(HeldRing, KeepsTheLastFewUnderRisingHandlesAndSaysWhatLeft) {
  HeldRing<std::string> ring(3, 8, "result", "results");
  for (const char* value : {"a", "b", "c", "d"}) ring.put(value);
  EXPECT_EQ(ring.find(1), nullptr);
  ASSERT_NE(ring.find(2), nullptr);
  EXPECT_EQ(*ring.find(2), "b");
  EXPECT_EQ(*ring.find(4), "d");
  EXPECT_EQ(ring.goneReason(1), "result 1 is not held: it has left the ring of 3 results (held: 2..4)");
}

TEST(HeldRing, TheOldestLeaveWhenTheWeightIsPastItsBoundButTheNewestStays) {
  HeldRing<std::string> ring(8, 8, "result", "results", 100);
  ring.put("a", 40);
  ring.put("b", 40);
  ring.put("c", 40);  // 120: "a" leaves
  EXPECT_EQ(ring.find(1), nullptr);
  EXPECT_NE(ring.find(2), nullptr);
  ring.put("huge", 500);  // past the bound alone: kept, the rest leave
  EXPECT_EQ(ring.find(3), nullptr);
  ASSERT_NE(ring.find(4), nullptr);
  EXPECT_EQ(*ring.find(4), "huge");
  ring.put("d", 10);  // "huge" leaves: 10 held
  EXPECT_EQ(ring.find(4), nullptr);
  EXPECT_NE(ring.find(5), nullptr);
}

TEST(HeldRing, AResultTakenStaysValidAfterItLeavesTheRing) {
  HeldRing<std::string> ring(1, 8, "result", "results");
  const std::uint64_t first = ring.put("kept by its reader");
  const auto taken = ring.find(first);
  ring.put("next");
  EXPECT_EQ(ring.find(first), nullptr);
  EXPECT_EQ(*taken, "kept by its reader");
}

TEST(HeldRing, ACapacityOutsideItsRangeIsRefused) {
  try {
    HeldRing<int> ring(0, 8, "frame", "pairs");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "a ring of pairs holds 1 to 8, got 0");
  }
  EXPECT_THROW(HeldRing<int>(9, 8, "frame", "pairs"), InvalidInput);
}

TEST(HeldRing, TwoRingsNeverShareAnId) {
  const HeldRing<int> a(1, 8, "x", "xs"), b(1, 8, "x", "xs");
  EXPECT_NE(a.id(), b.id());
}

TEST(HeldRing, AWaiterLearnsOfTheNextResultOrOfNone) {
  HeldRing<int> ring(2, 8, "x", "xs");
  ring.put(1);
  EXPECT_EQ(ring.newestAfter(0, 0ms), std::optional<std::uint64_t>(1));
  EXPECT_EQ(ring.newestAfter(1, 1ms), std::nullopt);
  std::thread producer([&] { ring.put(2); });
  EXPECT_EQ(ring.newestAfter(1, 10s), std::optional<std::uint64_t>(2));
  producer.join();
}

// --- leases ------------------------------------------------------------------

using Ring = HeldRing<std::string>;
constexpr auto kHour = std::chrono::hours(1);

TEST(HeldRingLeases, ALeasedResultStaysWhileNewerOnesComeAndTheOldestUnleasedLeaves) {
  Ring ring(4, 8, "result", "results");
  const std::uint64_t leased = ring.put("a cycle's pair");
  EXPECT_EQ(ring.lease(leased, kHour, "cycle"), Ring::LeaseOutcome::Leased);
  for (const char* value : {"b", "c", "d", "e", "f"}) ring.put(value);
  ASSERT_NE(ring.find(leased), nullptr);
  EXPECT_EQ(*ring.find(leased), "a cycle's pair");
  EXPECT_EQ(ring.find(2), nullptr);
  EXPECT_EQ(ring.goneReason(3), "result 3 is not held: it has left the ring of 4 results (held: 1, 4..6)");
}

TEST(HeldRingLeases, AtMostAllButOneAreLeasedSoTheRingNeverHoldsMoreThanItsCapacity) {
  Ring ring(3, 8, "result", "results");
  for (const char* value : {"a", "b", "c"}) ring.put(value);
  EXPECT_EQ(ring.maxLeases(), 2u);
  EXPECT_EQ(ring.lease(1, kHour, "one"), Ring::LeaseOutcome::Leased);
  EXPECT_EQ(ring.lease(2, kHour, "two"), Ring::LeaseOutcome::Leased);
  EXPECT_EQ(ring.lease(3, kHour, "three"), Ring::LeaseOutcome::AllLeased);
  EXPECT_EQ(ring.lease(1, kHour, "one"), Ring::LeaseOutcome::Leased) << "a lease held is taken again";
  EXPECT_EQ(ring.lease(9, kHour, "nine"), Ring::LeaseOutcome::NotHeld);
  const Ring::Leases leases = ring.leases();
  EXPECT_EQ(leases.held, 2u);
  EXPECT_EQ(leases.holders, 2u);
  ring.put("d");  // "c", the one unleased, leaves
  EXPECT_EQ(ring.find(3), nullptr);
  EXPECT_EQ(ring.goneReason(3), "result 3 is not held: it has left the ring of 3 results (held: 1..2, 4)");
}

TEST(HeldRingLeases, OnlyItsHolderEndsALeaseAndASecondReleaseIsHarmless) {
  Ring ring(2, 8, "result", "results");
  ring.put("a");
  ASSERT_EQ(ring.lease(1, kHour, "hmi"), Ring::LeaseOutcome::Leased);
  const auto holderIs = [](const char* who) { return [who](const std::string& holder) { return holder == who; }; };
  EXPECT_FALSE(ring.release(1, holderIs("intruder")));
  EXPECT_EQ(ring.leases().held, 1u);
  EXPECT_TRUE(ring.release(1, holderIs("hmi")));
  EXPECT_FALSE(ring.release(1, holderIs("hmi")));
  EXPECT_FALSE(ring.release(7, holderIs("hmi")));
  ring.put("b");
  ring.put("c");  // released, "a" leaves as any other
  EXPECT_EQ(ring.find(1), nullptr);
}

TEST(HeldRingLeases, ALeaseEndsOnceItsResultWentUnreadForItsLength) {
  Ring ring(2, 8, "result", "results");
  ring.put("a dead client's");
  ASSERT_EQ(ring.lease(1, std::chrono::milliseconds(1), "dead"), Ring::LeaseOutcome::Leased);
  std::this_thread::sleep_for(20ms);  // past the lease's length: over, however late this thread runs
  EXPECT_EQ(ring.leases().held, 0u);
  ring.put("b");
  ring.put("c");
  EXPECT_EQ(ring.find(1), nullptr);
}

TEST(HeldRingLeases, EachReadRunsTheLeaseAgain) {
  Ring ring(2, 8, "result", "results");
  ring.put("read");
  ASSERT_EQ(ring.lease(1, kHour, "cycle"), Ring::LeaseOutcome::Leased);
  std::this_thread::sleep_for(20ms);
  const auto before = ring.leases().firstEndsIn;
  EXPECT_LT(before, kHour);
  ASSERT_NE(ring.find(1), nullptr);
  EXPECT_GT(ring.leases().firstEndsIn, before);
}

}  // namespace
}  // namespace fv
