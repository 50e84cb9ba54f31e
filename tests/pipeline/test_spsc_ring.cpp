#include <catch2/catch.hpp>

#include <cstdint>
#include <thread>

#include "pipeline/spsc_ring.hpp"

TEST_CASE("the ring holds capacity values, in order", "[ring]") {
  rt::SpscRing<int> ring(3);  // rounded up to 4
  REQUIRE(ring.capacity() == 4);
  for (int i = 0; i < 4; ++i) REQUIRE(ring.push(i));
  REQUIRE_FALSE(ring.push(99));
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    REQUIRE(ring.pop(v));
    REQUIRE(v == i);
  }
  REQUIRE_FALSE(ring.pop(v));
  REQUIRE(ring.empty());
}

TEST_CASE("two threads hammering the ring lose and reorder nothing", "[ring][threads]") {
  constexpr std::uint64_t kCount = 2000000;
  rt::SpscRing<std::uint64_t> ring(8);  // small, so both sides hit full and empty often
  std::uint64_t sum = 0, next_expected = 0;
  bool in_order = true;
  std::thread consumer([&] {
    std::uint64_t v = 0;
    while (next_expected < kCount) {
      if (ring.pop(v)) {
        in_order = in_order && (v == next_expected);
        sum += v;
        ++next_expected;
      }
    }
  });
  for (std::uint64_t i = 0; i < kCount;) {
    if (ring.push(i)) ++i;
  }
  consumer.join();
  REQUIRE(in_order);
  REQUIRE(next_expected == kCount);
  REQUIRE(sum == kCount * (kCount - 1) / 2);
}

TEST_CASE("pointers to buffers written before push are seen complete after pop", "[ring][threads]") {
  struct Buffer {
    std::uint64_t a = 0, b = 0;
  };
  constexpr int kRounds = 200000;
  Buffer buffers[4];
  rt::SpscRing<Buffer*> full(4), free_ring(4);
  for (auto& b : buffers) free_ring.push(&b);
  bool consistent = true;
  std::thread consumer([&] {
    Buffer* b = nullptr;
    for (int got = 0; got < kRounds;) {
      if (!full.pop(b)) continue;
      consistent = consistent && (b->a * 3 == b->b);
      ++got;
      while (!free_ring.push(b)) {
      }
    }
  });
  Buffer* b = nullptr;
  for (int i = 0; i < kRounds; ++i) {
    while (!free_ring.pop(b)) {
    }
    b->a = static_cast<std::uint64_t>(i);
    b->b = static_cast<std::uint64_t>(i) * 3;
    while (!full.push(b)) {
    }
  }
  consumer.join();
  REQUIRE(consistent);
}
