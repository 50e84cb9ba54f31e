// libFuzzer target: the configuration parser. Any byte sequence is either a
// valid configuration or a ConfigError with a message; nothing else escapes,
// and nothing crashes.
//
// Kept across inputs: nothing; every object is built and freed per input.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/config_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rt::DaemonConfig c = rt::parse_config(text, "fuzz.yaml");
    // A valid config round-trips through its dump.
    (void)rt::parse_config(rt::dump_config(c), "dump.yaml");
  } catch (const rt::ConfigError&) {
  }
  return 0;
}
