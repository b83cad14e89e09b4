#pragma once
// The binary form of a run's state inside a checkpoint (fourpop/io/checkpoint.hpp; docs/deploy.md,
// "Checkpoints"): a StateWriter appends values to a byte string, a StateReader takes them back in
// the same order. Numbers are stored as the machine holds them (little-endian x86-64 doubles, bit
// for bit, NaN payloads included), so a resumed run continues from exactly the state it left.
// Sections start with a four-letter tag the reader checks, so a reader that got out of step
// fails at the next tag instead of reading one field as another. Every failure of the reader
// (a short payload, a tag out of place, a count that disagrees with the state) is a
// CheckpointError naming what it was reading.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "fourpop/material/registered_material_model.hpp"
#include "fourpop/sph/particles.hpp"
#include "fourpop/sph/sph_rates.hpp"

namespace fourpop {

// A checkpoint that cannot be written, or that is refused on reading (corrupt, truncated, of
// another format, code or spec): the message says which and why.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  // The start of a section: exactly four characters.
  void tag(std::string_view four);
  // Bytes as they are, without a length (a file's magic).
  void literal(std::string_view bytes) { raw(bytes.data(), bytes.size()); }
  void u8(std::uint8_t v) { raw(&v, 1); }
  void u32(std::uint32_t v) { raw(&v, sizeof v); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void flag(bool v) { u8(v ? 1 : 0); }
  void text(std::string_view s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  // A count, then the elements' bytes.
  template <class T>
  void values(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    u64(v.size());
    raw(v.data(), v.size() * sizeof(T));
  }

  const std::string& bytes() const noexcept { return bytes_; }

 private:
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  std::string bytes_;
};

class StateReader {
 public:
  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  // Throws CheckpointError unless the next four bytes are `four`.
  void expect_tag(std::string_view four);
  std::uint8_t u8() { return scalar<std::uint8_t>("a byte"); }
  std::uint32_t u32() { return scalar<std::uint32_t>("a 32-bit count"); }
  std::uint64_t u64() { return scalar<std::uint64_t>("a 64-bit count"); }
  double f64() { return scalar<double>("a number"); }
  bool flag();
  std::string text();
  // Replaces `out` with the stored elements; `what` names them in a message.
  template <class T>
  void values(std::vector<T>& out, const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t count = u64();
    if (count > remaining() / sizeof(T)) short_of(what);
    out.resize(count);
    if (count) std::memcpy(out.data(), take(count * sizeof(T), what), count * sizeof(T));
  }
  // The same, refused unless there are `expected` elements.
  template <class T>
  void values(std::vector<T>& out, const char* what, std::uint64_t expected) {
    values(out, what);
    if (out.size() != expected) count_mismatch(what, out.size(), expected);
  }

  std::size_t remaining() const noexcept { return bytes_.size() - at_; }
  std::size_t position() const noexcept { return at_; }
  // Throws unless every byte was read.
  void expect_end() const;

 private:
  template <class T>
  T scalar(const char* what) {
    T v;
    std::memcpy(&v, take(sizeof v, what), sizeof v);
    return v;
  }
  const char* take(std::size_t size, const char* what);
  [[noreturn]] void short_of(const char* what) const;
  [[noreturn]] void count_mismatch(const char* what, std::uint64_t got,
                                   std::uint64_t expected) const;

  std::string_view bytes_;
  std::size_t at_ = 0;
};

// Every array of a particle set (kParticleRealArrays, the material history's arrays, body, id),
// each with the set's size.
void write_particles(StateWriter& w, const ParticleSet& p);
void read_particles(StateReader& r, ParticleSet& p);

// Every array of a rate set (the integrator's rates at the step start), each of `particles`
// values on reading.
void write_rates(StateWriter& w, const SphRates& rates);
void read_rates(StateReader& r, SphRates& rates, std::size_t particles);

// The material update's cache (its values enter the next committed update's energy sums), array by
// array as RunMaterialModel::Cache::arrays() lists them.
void write_material_cache(StateWriter& w, const RunMaterialModel::Cache& cache);
void read_material_cache(StateReader& r, RunMaterialModel::Cache& cache);

}  // namespace fourpop
