// libFuzzer target: spec JSON parser + validator (properties in fuzz_properties.hpp).
// Built and run by scripts/fuzz.sh; the GoogleTest property run covers the same in CI.
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_properties.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken =
      fourpop::fuzz::check_spec_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!broken.empty()) {
    std::fprintf(stderr, "property broken: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
