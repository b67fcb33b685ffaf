#include "heliotrope/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace heliotrope {
namespace {

class ParallelForTest : public ::testing::TestWithParam<int> {};

TEST_P(ParallelForTest, DoesEveryIndexExactlyOnce) {
  for (const long n : {0L, 1L, 7L, 1000L}) {
    std::vector<std::atomic<int>> calls(static_cast<std::size_t>(n));
    ParallelFor(n, GetParam(), [&](long k) { calls[static_cast<std::size_t>(k)].fetch_add(1); });
    for (long k = 0; k < n; ++k) EXPECT_EQ(calls[static_cast<std::size_t>(k)].load(), 1) << k;
  }
}

TEST_P(ParallelForTest, ForwardsTheExceptionAndStopsTakingWork) {
  constexpr long kN = 1'000'000, kThrowing = 100;
  std::atomic<long> done{0};
  try {
    ParallelFor(kN, GetParam(), [&](long k) {
      if (k == kThrowing) throw std::runtime_error("index " + std::to_string(k));
      // The indices after it take 100 µs each: were the worker that throws descheduled on a
      // loaded machine, the others could not reach kN / 2 in less than seconds.
      if (k > kThrowing) std::this_thread::sleep_for(std::chrono::microseconds(100));
      done.fetch_add(1);
    });
    FAIL() << "the exception was not forwarded";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "index 100");
  }
  if (GetParam() == 1) {
    EXPECT_EQ(done.load(), kThrowing);  // in order: the indices before it, none after
  } else {
    EXPECT_LT(done.load(), kN / 2);  // the others stopped long before the end
  }
}

TEST_P(ParallelForTest, ForwardsOneExceptionWhenEveryIndexThrows) {
  std::atomic<long> calls{0};
  EXPECT_THROW(ParallelFor(1000, GetParam(),
                           [&](long) {
                             calls.fetch_add(1);
                             throw std::logic_error("every index");
                           }),
               std::logic_error);
  EXPECT_LE(calls.load(), GetParam());  // each worker stops at its first
}

INSTANTIATE_TEST_SUITE_P(Threads, ParallelForTest, ::testing::Values(1, 2, 8));

}  // namespace
}  // namespace heliotrope
