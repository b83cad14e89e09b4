#pragma once
// A small libFuzzer-style mutator for the GoogleTest property run: byte flips, insertions,
// deletions, duplications, dictionary tokens and splices of corpus entries, deterministic for a
// seed. Not coverage-guided (that is what the libFuzzer targets in scripts/fuzz.sh add).
#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace fourpop::fuzz {

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<std::string> corpus, std::vector<std::string> dictionary)
      : random_(seed), corpus_(std::move(corpus)), dictionary_(std::move(dictionary)) {}

  std::string next() {
    std::string input = corpus_.empty() ? std::string() : corpus_[pick(corpus_.size())];
    const std::size_t rounds = 1 + pick(6);
    for (std::size_t i = 0; i < rounds; ++i) mutate(input);
    if (input.size() > 4096) input.resize(4096);
    return input;
  }

  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
  }

 private:
  void mutate(std::string& s) {
    switch (pick(7)) {
      case 0:  // flip a byte
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(pick(256));
        break;
      case 1:  // insert a byte
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(pick(s.size() + 1)),
                 static_cast<char>(pick(256)));
        break;
      case 2: {  // delete a range
        if (s.empty()) break;
        const std::size_t at = pick(s.size());
        s.erase(at, 1 + pick(std::min<std::size_t>(16, s.size() - at)));
        break;
      }
      case 3: {  // duplicate a range
        if (s.empty()) break;
        const std::size_t at = pick(s.size());
        const std::string part = s.substr(at, 1 + pick(32));
        s.insert(pick(s.size() + 1), part);
        break;
      }
      case 4:
      case 5:  // insert or overwrite with a dictionary token
        if (!dictionary_.empty()) {
          const std::string& token = dictionary_[pick(dictionary_.size())];
          const std::size_t at = pick(s.size() + 1);
          if (pick(2) == 0 || at == s.size())
            s.insert(at, token);
          else
            s.replace(at, std::min(token.size(), s.size() - at), token);
        }
        break;
      default: {  // splice with another corpus entry
        if (corpus_.empty()) break;
        const std::string& other = corpus_[pick(corpus_.size())];
        s = s.substr(0, pick(s.size() + 1)) + other.substr(pick(other.size() + 1));
        break;
      }
    }
  }

  std::mt19937_64 random_;
  std::vector<std::string> corpus_;
  std::vector<std::string> dictionary_;
};

// The tokens the targets care about (also tests/fuzz/*.dict for libFuzzer).
inline std::vector<std::string> spec_json_dictionary() {
  return {"{",
          "}",
          "[",
          "]",
          ",",
          ":",
          "\"",
          ",}",
          ",]",
          "NaN",
          "\"NaN\"",
          "Infinity",
          "\"-Infinity\"",
          "1e999",
          "-1e999",
          "1e-999",
          "0x10",
          "-0",
          "01",
          "null",
          "true",
          "\\u0000",
          "\\ud800",
          "\"target\"",
          "\"projectile\"",
          "\"radius_m\"",
          "\"radiusM\"",
          "\"filling_factor\"",
          "\"velocity_mps\"",
          "\"velocityMps\"",
          "\"impact_parameter_m\"",
          "\"lattice_spacing_m\"",
          "\"end_time_s\"",
          "\"material\"",
          "\"preset\"",
          "\"overrides\"",
          "\"numerics\"",
          "\"kernel\"",
          "\"threads\"",
          "\"snapshots\"",
          "\"count\"",
          "\"directory\"",
          "\"angular_velocity_radps\"",
          "\"x\"",
          "\"courant_factor\"",
          "\"wendland_c2\"",
          "\"bulk_modulus_rbd_pa\"",
          "4294967296",
          "-1",
          "0",
          "0.0026",
          "1e-6",
          "100"};
}

inline std::vector<std::string> filter_dictionary() {
  return {"=",
          ":",
          "inf",
          "-inf",
          "+inf",
          "Infinity",
          "nan",
          "NaN",
          "-nan",
          "0x10",
          "1e999",
          "1e-999",
          "-",
          "+",
          ".",
          "e",
          "E",
          "velocity_mps",
          "largest_mass_kg",
          "kappa",
          "target_radius_m",
          "priority",
          "' OR 1=1 --",
          "\"",
          ";",
          " ",
          "\t",
          "0",
          "-0",
          "5"};
}

}  // namespace fourpop::fuzz
