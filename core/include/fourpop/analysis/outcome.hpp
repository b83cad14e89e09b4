#pragma once
// The plain C++ form of fourpop.v1.Outcome (proto/fourpop/v1/collision.proto): the
// four-population record of one collision (docs/model.md §6–§8). Field meanings and units are those
// of the proto; the daemon and the CLI map this onto the message one to one.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fourpop/run_result.hpp"
#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

struct Population {
  double mass_kg = 0;
  std::uint64_t particles = 0;
  std::uint64_t fragments = 0;
  double filling_factor_mean = 0;
  double filling_factor_min = 0;
  double filling_factor_max = 0;
  double translational_energy_j = 0;
  double rotational_energy_j = 0;
  double vibrational_energy_j = 0;
  double speed_mps = 0;
  double radius_m = 0;
  double projectile_fraction = 0;
};

struct PowerLawFit {
  double kappa = 0;
  double mu_pw = 0;
  double fit_min_mass_kg = 0;
  double fit_max_mass_kg = 0;
  std::uint32_t fit_points = 0;
  double r_squared = 0;
  bool valid = false;
  std::vector<double> fragment_masses_kg;  // descending
};

struct FillingFactorHistogram {
  double bin_width = 0.01;
  double lower_edge = 0;
  std::vector<double> mass_kg;
};

// unresolved: the run reached its cap before it settled (docs/model.md §8); populations still hold.
enum class BroadClass { unspecified, sticking, bouncing, fragmentation, unresolved };
enum class GuttlerType {
  unspecified,
  s1_s3,
  s4,
  b1,
  b2,
  f1,
  f2,
  f3,
  sticking_fragmentation_transition,
  bouncing_fragmentation_transition
};

struct Classification {
  BroadClass broad = BroadClass::unspecified;
  GuttlerType guttler = GuttlerType::unspecified;
  bool transition = false;
  double mass_tolerance = 0;
  std::uint64_t max_ejected_particles = 0;
  double debris_mass_tolerance = 0;
  // F2 (erosion, m1 ≲ m_t) rather than F1: the largest fragment kept at least (1 − this) of m_t.
  double erosion_mass_fraction = 0;
  // F3 rather than S4: the largest fragment grew by less than this fraction of m_p while a second
  // fragment and a power-law population exist (the projectile was shattered, not accreted).
  double accretion_fraction = 0;
  std::string reason;
};

struct EnergyBudget {
  double initial_j = 0, final_j = 0, dissipated_j = 0;              // centre-of-mass frame
  double lab_initial_j = 0, lab_final_j = 0, lab_dissipated_j = 0;  // lab frame
  double removed_j = 0;
};

struct MassTransfer {
  double projectile_mass_in_largest_kg = 0;
  double target_mass_in_second_kg = 0;
};

struct FragmentRecord {
  double mass_kg = 0;
  std::uint64_t particles = 0;
  double filling_factor_mean = 0;
  Vec3 velocity_mps{0, 0, 0};
  double translational_energy_j = 0;
  double rotational_energy_j = 0;
  double vibrational_energy_j = 0;
  double projectile_fraction = 0;
};

struct Provenance {
  std::string code_version;
  std::string material_preset;
  std::map<std::string, double> material;  // resolved parameters
  Numerics numerics;                       // resolved numerics
  std::map<std::string, std::string> choices;
  std::string created_at;  // RFC 3339 UTC
};

struct Outcome {
  CollisionSpec spec;
  Population largest, second, power_law, sub_resolution;
  PowerLawFit power_law_fit;
  FillingFactorHistogram power_law_filling_factor;
  Classification classification;
  EnergyBudget energy;
  double removed_mass_kg = 0;
  MassTransfer mass_transfer;
  InitialBodies initial;
  SimulationDiagnostics diagnostics;
  std::uint64_t final_particles = 0;
  Provenance provenance;
  std::vector<FragmentRecord> fragments;  // fragments of >= 2 particles, by mass, descending
  // Settling (docs/model.md §8): whether the populations had settled when the run stopped.
  bool settled = false;
  double settled_time_s = 0;  // s; 0 when not settled
  StopReason stop_reason = StopReason::unspecified;
  NotSettledReason not_settled_reason = NotSettledReason::none;
  double end_time_cap_s = 0;  // the cap the run had, s
};

const char* broad_class_name(BroadClass c);    // "STICKING", ... as in the proto enum
const char* guttler_type_name(GuttlerType t);  // "S1_S3", ... as in the proto enum

}  // namespace fourpop
