#include "fourpop/io/state_stream.hpp"

#include <array>
#include <sstream>

namespace fourpop {
namespace {

// The rate arrays, in the order they are stored. A new array in SphRates must be added here, or a
// resumed run would start its next step from zeros: the size check below fails the build first.
constexpr std::array<std::vector<double> SphRates::*, 15> kRateArrays{
    &SphRates::ax,           &SphRates::ay,
    &SphRates::az,           &SphRates::density_rate,
    &SphRates::sxx_rate,     &SphRates::syy_rate,
    &SphRates::sxy_rate,     &SphRates::sxz_rate,
    &SphRates::syz_rate,     &SphRates::max_viscous_mu,
    &SphRates::sound_speed,  &SphRates::viscosity_speed,
    &SphRates::stress_power, &SphRates::tensile_power,
    &SphRates::viscous_power};
static_assert(sizeof(SphRates) == kRateArrays.size() * sizeof(std::vector<double>),
              "SphRates gained a member: add it to kRateArrays (checkpoints)");

using Cache = RunMaterialModel::Cache;
static_assert(sizeof(Cache) == Cache::arrays().size() * sizeof(std::vector<double>),
              "the material cache gained a member: add it to its arrays() (checkpoints)");

}  // namespace

void StateWriter::tag(std::string_view four) {
  if (four.size() != 4) throw std::logic_error("StateWriter: a section tag has four characters");
  raw(four.data(), 4);
}

void StateReader::expect_tag(std::string_view four) {
  const std::size_t at = at_;
  const std::string_view got(take(4, "a section tag"), 4);
  if (got != four) {
    std::ostringstream m;
    m << "section '" << four << "' expected at byte " << at << " of the payload, found another";
    throw CheckpointError(m.str());
  }
}

bool StateReader::flag() {
  const std::uint8_t v = u8();
  if (v > 1) throw CheckpointError("a flag holds " + std::to_string(v) + ", not 0 or 1");
  return v == 1;
}

std::string StateReader::text() {
  const std::uint64_t size = u64();
  if (size > remaining()) short_of("a text");
  return std::string(take(size, "a text"), size);
}

void StateReader::expect_end() const {
  if (remaining())
    throw CheckpointError(std::to_string(remaining()) + " bytes left over after the last section");
}

const char* StateReader::take(std::size_t size, const char* what) {
  if (size > remaining()) short_of(what);
  const char* data = bytes_.data() + at_;
  at_ += size;
  return data;
}

void StateReader::short_of(const char* what) const {
  std::ostringstream m;
  m << "the payload ends at byte " << bytes_.size() << " while reading " << what;
  throw CheckpointError(m.str());
}

void StateReader::count_mismatch(const char* what, std::uint64_t got,
                                 std::uint64_t expected) const {
  std::ostringstream m;
  m << what << ": " << got << " values stored, " << expected << " expected";
  throw CheckpointError(m.str());
}

// The set's real arrays, then the material history's (for_each_real_array_pair's order): with the
// Sirono history that is the byte layout of the set that held the history itself.
void write_particles(StateWriter& w, const ParticleSet& p) {
  w.u64(p.size());
  w.u32(std::uint32_t(kParticleRealArrayCount));
  for_each_real_array_pair(p, p, [&w](const auto& a, const auto&) { w.values(a); });
  w.values(p.body);
  w.values(p.id);
}

void read_particles(StateReader& r, ParticleSet& p) {
  const std::uint64_t n = r.u64();
  if (r.u32() != kParticleRealArrayCount)
    throw CheckpointError("the particle set has another number of arrays than this code's");
  for_each_real_array_pair(p, p,
                           [&r, n](auto& a, const auto&) { r.values(a, "a particle array", n); });
  r.values(p.body, "the particles' body ids", n);
  r.values(p.id, "the particles' ids", n);
}

void write_rates(StateWriter& w, const SphRates& rates) {
  for (auto member : kRateArrays) w.values(rates.*member);
}

void read_rates(StateReader& r, SphRates& rates, std::size_t particles) {
  for (auto member : kRateArrays) r.values(rates.*member, "a rate array", particles);
}

void write_material_cache(StateWriter& w, const RunMaterialModel::Cache& cache) {
  for (auto member : Cache::arrays()) w.values(cache.*member);
}

void read_material_cache(StateReader& r, RunMaterialModel::Cache& cache) {
  for (auto member : Cache::arrays()) r.values(cache.*member, "a material cache array");
}

}  // namespace fourpop
