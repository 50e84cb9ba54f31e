// Shared by the DDS tests: a config on a private loopback domain, and a
// condition polled until a deadline.
#pragma once

#include <chrono>
#include <cstdlib>
#include <thread>

#include "config/daemon_config.hpp"
#include "process.hpp"

namespace rt::test {

// Cyclone on loopback (tests/cyclonedds-loopback.xml) in a domain of this test's own.
inline DdsConfig loopback_config(int salt) {
  for (const auto& [k, v] : loopback_dds_env()) setenv(k.c_str(), v.c_str(), 1);
  DdsConfig c;
  c.domain_id = unique_domain(salt);
  return c;
}

// eventually(f, ms): tests/process.hpp.

}  // namespace rt::test
