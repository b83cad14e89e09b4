#pragma once
// The Sirono-type porosity model with the calibrated strength curves of Geretshauser et al.
// (2010), MODEL.md §3: strength curves, moduli, the elastic branch with plastic history, and the
// per-particle pressure update. Pure functions over MaterialParameters.
#include "fourpop/material/material_parameters.hpp"

namespace fourpop {

// MODEL.md §3, Σ(φ): compressive strength (Pa, positive). Constant below φ_min + ε, +∞ at and
// above φ_max.
double compressive_strength(double filling_factor, const MaterialParameters& m);

// dΣ/dφ (Pa); 0 on the constant extension, +∞ at and above φ_max.
double compressive_strength_slope(double filling_factor, const MaterialParameters& m);

// MODEL.md §3, T(φ) = −10^(a + b φ) Pa: tensile strength (negative).
double tensile_strength(double filling_factor, const MaterialParameters& m);

// MODEL.md §3, Y(φ) = sqrt(Σ |T|): shear strength (Pa); +∞ where Σ is.
double shear_strength(double filling_factor, const MaterialParameters& m);

// MODEL.md §3, K(φ) = K0 (φ/φ_RBD)^γ (Pa).
double bulk_modulus(double filling_factor, const MaterialParameters& m);

// MODEL.md §3, μ(φ) = (μ/K) K(φ) (Pa).
double shear_modulus(double filling_factor, const MaterialParameters& m);

// The plastic history of one particle: its current elastic branch and where that branch meets
// the strength curves. φc− < φ0′ < φc+. φc+ = +∞ when the branch never meets Σ below φ_max;
// φc− = 0 when it never meets T.
struct PorosityHistory {
  double reference_filling_factor;  // φ0′: zero-pressure filling factor of the branch
  double critical_compression;      // φc+: p_el(φc+) = Σ(φc+)
  double critical_tension;          // φc−: p_el(φc−) = T(φc−)
};

// MODEL.md §3, elastic branch p_el(φ) = K(φ0′) (φ/φ0′ − 1) (Pa).
double elastic_pressure(double filling_factor, double reference_filling_factor,
                        const MaterialParameters& m);

// φc± of the branch through φ0′ (both recomputed together, MODEL.md §3).
PorosityHistory branch_history(double reference_filling_factor, const MaterialParameters& m);

// The φ0′ whose branch passes through (φ, p), solving K(φ0′)(φ/φ0′ − 1) = p (the implicit form,
// MODEL.md §3). Compression (p > 0) gives φ0′ < φ, tension (p < 0) φ0′ > φ.
double reference_filling_factor_through(double filling_factor, double pressure,
                                        const MaterialParameters& m);

// Initial state of a body at filling factor φ: φ0′ = φ, p = 0 (MODEL.md §3).
PorosityHistory initial_porosity_history(double filling_factor, const MaterialParameters& m);

enum class PorosityRegime { elastic, plastic_compaction, plastic_expansion };

struct PorosityUpdate {
  double pressure;          // Pa
  PorosityHistory history;  // the history to commit if the step is accepted
  PorosityRegime regime;
};

// MODEL.md §3, the porosity EOS with history: pressure at φ and the (possibly reset) history.
// Pure: the caller decides whether to commit the returned history (only on accepted steps).
// For φ >= φ_max no compressive yield exists (Σ = ∞): the current branch stays elastic.
PorosityUpdate update_porosity(double filling_factor, const PorosityHistory& history,
                               const MaterialParameters& m);

}  // namespace fourpop
