// roadside-bench --traffic (traffic_bench.cpp).
#pragma once

namespace rt::bench {

// Runs the traffic stage on the busy synthetic site and prints its figures.
int run_traffic_bench(int frames, int warmup);

}  // namespace rt::bench
