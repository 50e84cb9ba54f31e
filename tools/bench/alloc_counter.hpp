// Heap allocation counter for the benchmark binaries only: malloc, calloc,
// realloc and the aligned allocators are interposed (operator new ends in
// malloc), so C++ and C code (Cyclone DDS) are both counted. Counts are per
// thread, so the measuring thread sees its own allocations and not those of
// Cyclone's background threads. Link alloc_counter.cpp into a benchmark
// executable, never into a library.
#pragma once

#include <cstdint>

namespace rt::bench {

// False in sanitizer builds, which interpose the allocator themselves (counts stay 0).
bool allocation_hook_active() noexcept;
// Allocations (malloc/calloc/realloc/aligned) made by the calling thread so far.
std::uint64_t thread_allocations() noexcept;
// Allocations made by every thread of the process so far.
std::uint64_t process_allocations() noexcept;

}  // namespace rt::bench
