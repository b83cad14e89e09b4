#pragma once
// The Sirono-type porosity model with the calibrated strength curves of Geretshauser et al.
// (2010), docs/model.md §3: strength curves, moduli, the elastic branch with plastic history, and
// the per-particle pressure update. Pure functions over MaterialParameters.
#include "fourpop/material/material_parameters.hpp"

namespace fourpop {

// docs/model.md §3, Σ(φ): compressive strength (Pa, positive). Constant below φ_min + ε, +∞ at and
// above φ_max.
double compressive_strength(double filling_factor, const MaterialParameters& m);

// dΣ/dφ (Pa); 0 on the constant extension, +∞ at and above φ_max.
double compressive_strength_slope(double filling_factor, const MaterialParameters& m);

// docs/model.md §3, T(φ) = −10^(a + b φ) Pa: tensile strength (negative).
double tensile_strength(double filling_factor, const MaterialParameters& m);
// Whether a committed state lies on the tension branch p = T(φ) (failing in tension, plastic
// expansion; docs/model.md §3), to a relative 1e-9 for the round-off of the reset.
bool at_tensile_yield(double pressure, double filling_factor, const MaterialParameters& m);

// docs/model.md §3, Y(φ) = sqrt(Σ |T|): shear strength (Pa); +∞ where Σ is.
double shear_strength(double filling_factor, const MaterialParameters& m);

// A lower bound of Y(φ) over lowest <= φ <= highest, from Y at the ends (Σ never decreases with
// φ, |T| is monotonic): a stress update skips Y(φ) for a particle whose J2 lies below it.
double shear_strength_lower_bound(double lowest, double highest, const MaterialParameters& m);

// docs/model.md §3, K(φ) = K0 (φ/φ_RBD)^γ (Pa).
double bulk_modulus(double filling_factor, const MaterialParameters& m);

// docs/model.md §3, μ(φ) = (μ/K) K(φ) (Pa).
double shear_modulus(double filling_factor, const MaterialParameters& m);

// The plastic history of one particle: its current elastic branch and where that branch meets
// the strength curves. φc− < φ0′ < φc+. φc+ = +∞ when the branch never meets Σ below φ_max;
// φc− = 0 when it never meets T.
struct PorosityHistory {
  double reference_filling_factor;  // φ0′: zero-pressure filling factor of the branch
  double critical_compression;      // φc+: p_el(φc+) = Σ(φc+)
  double critical_tension;          // φc−: p_el(φc−) = T(φc−)
};

// docs/model.md §3, elastic branch p_el(φ) = K(φ0′) (φ/φ0′ − 1) (Pa).
double elastic_pressure(double filling_factor, double reference_filling_factor,
                        const MaterialParameters& m);
// The same with K(φ0′) given (the update, the cache and the crossing searches have it).
double elastic_pressure(double filling_factor, double reference_filling_factor,
                        double reference_bulk_modulus);

// Elastic energy stored per unit mass on the branch through φ0′ at φ (J/kg): the pressure work
// ∫ p_el dV along the branch from φ0′, = K(φ0′)/ρ_s [ln(φ/φ0′)/φ0′ + 1/φ − 1/φ0′] ≥ 0.
double elastic_energy_per_mass(double filling_factor, double reference_filling_factor,
                               const MaterialParameters& m);
// The same with K(φ0′) given (a PorosityUpdate carries it), saving its exp and log.
double elastic_energy_per_mass(double filling_factor, double reference_filling_factor,
                               double reference_bulk_modulus, const MaterialParameters& m);

// Whether a state at φ on the branch with φc+ = `critical_compression` loads along Σ: an accepted
// state on Σ sits at its own φc+ (the branch was reset through it), to a relative 1e-9.
inline bool on_compaction_curve(double filling_factor, double critical_compression) {
  return filling_factor >= critical_compression * (1 - 1e-9);
}

// φc± of the branch through φ0′ (both recomputed together, docs/model.md §3).
PorosityHistory branch_history(double reference_filling_factor, const MaterialParameters& m);

// The φ0′ whose branch passes through (φ, p), solving K(φ0′)(φ/φ0′ − 1) = p (the implicit form,
// docs/model.md §3). Compression (p > 0) gives φ0′ < φ, tension (p < 0) φ0′ > φ. NaN where no
// branch of the family passes through (φ, p): in compression the branches through φ reach at most
// K(x)/(γ − 1) at x = φ(γ − 1)/γ, and Σ exceeds that close to φ_max.
double reference_filling_factor_through(double filling_factor, double pressure,
                                        const MaterialParameters& m);

// The dense end of compaction (docs/model.md §3, "the dense end"). Σ diverges at φ_max while every
// elastic branch has a finite slope K(φ0′)/φ0′. Beyond the filling factor φ_t at which Σ becomes
// stiffer than the branch through (φ_t, Σ(φ_t)) (dΣ/dφ = K(φ0′)/φ0′), an increment of load
// from a state on Σ gives an elastic trial pressure below Σ: compaction stops there. That branch
// is the densest one compaction can reach; loading beyond φ_t continues elastically on it, across
// φ_max, so p stays continuous, non-decreasing and finite (≈ 0.56 and 20 kPa for the SiO2 dust).
struct CompactionLimit {
  double filling_factor;       // φ_t, 1
  double pressure;             // Σ(φ_t), Pa
  PorosityHistory branch;      // the branch through (φ_t, Σ(φ_t)); its φc+ is +∞
  double branch_bulk_modulus;  // K(φ0′) of that branch, Pa
};

// φ_t and its branch, found by bisection on dΣ/dφ − K(φ0′)/φ0′ (once per run: it costs a few
// hundred root solves).
CompactionLimit compaction_limit(const MaterialParameters& m);

// Initial state of a body at filling factor φ: φ0′ = φ, p = 0 (docs/model.md §3).
PorosityHistory initial_porosity_history(double filling_factor, const MaterialParameters& m);

enum class PorosityRegime { elastic, plastic_compaction, plastic_expansion };

struct PorosityUpdate {
  double pressure;          // Pa
  PorosityHistory history;  // the history to commit if the step is accepted
  PorosityRegime regime;
  double reference_bulk_modulus;  // K(φ0′) of that history's branch, Pa
};

// docs/model.md §3, the porosity EOS with history: pressure at φ and the (possibly reset) history.
// Pure: the caller decides whether to commit the returned history (only on accepted steps).
// The result of one update equals that of many small ones along a monotone path (a large
// increment lands where small ones would):
// - φ > φc+: compaction along Σ up to min(φ, φ_t); past φ_t, elastic on the densest branch.
// - φ < φc−: expansion along T, φ0′ reset through (φ, T(φ)).
// - otherwise elastic on the current branch. Where the reset has no root, the current branch
//   (which passes through the state the particle is in) is kept: the update is elastic.
// With reset_history = false (an update that will not be committed, such as the integrator's
// predicted state) the pressure and regime are the same, but a plastic update keeps the old
// history instead of computing the reset branch's φc+ and φc− (two root searches).
PorosityUpdate update_porosity(double filling_factor, const PorosityHistory& history,
                               const MaterialParameters& m, const CompactionLimit& limit,
                               bool reset_history = true);
// The same with K(φ0′) of `history` given (it costs an exp and a log; the per-particle update
// remembers it while a particle stays on its branch).
PorosityUpdate update_porosity(double filling_factor, const PorosityHistory& history,
                               double reference_bulk_modulus, const MaterialParameters& m,
                               const CompactionLimit& limit, bool reset_history = true);

}  // namespace fourpop
