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

}  // namespace
}  // namespace fv
