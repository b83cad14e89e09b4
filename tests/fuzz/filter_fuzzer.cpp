// libFuzzer target: the query filter parser with the daemon's catalogue behind it (properties in
// fuzz_properties.hpp). Built and run by scripts/fuzz.sh.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_properties.hpp"

namespace {

fourpop::catalogue::Catalogue& catalogue() {
  // In the working directory (scripts/fuzz.sh runs in $FUZZ_DIR); one empty catalogue per run.
  static const std::string path = "filter-fuzz-" + std::to_string(::getpid()) + ".db";
  static fourpop::catalogue::Catalogue instance(path);
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken = fourpop::fuzz::check_filter(
      std::string_view(reinterpret_cast<const char*>(data), size), &catalogue());
  if (!broken.empty()) {
    std::fprintf(stderr, "property broken: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
