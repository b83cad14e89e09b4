#pragma once
// Monaghan (1992) artificial viscosity, MODEL.md §4. Every argument is symmetric in i and j (the
// caller passes pair means and v_ij·r_ij, which is the same from both sides), so Π_ij = Π_ji
// bit for bit and the momentum equation stays antisymmetric.
namespace fourpop {

// Π_ij for a pair with v_ij·r_ij = `approach` (< 0 when approaching), mean smoothing length h̄,
// mean sound speed c̄, mean density ρ̄; μ_ij = h̄ v_ij·r_ij / (r² + 0.01 h̄²). Zero for receding
// pairs. `mu` returns μ_ij (for the time-step limit).
inline double monaghan_viscosity(double approach, double r2, double h, double sound_speed,
                                 double density, double alpha, double beta, double& mu) noexcept {
  if (approach >= 0) {
    mu = 0;
    return 0;
  }
  mu = h * approach / (r2 + 0.01 * h * h);
  return (-alpha * sound_speed * mu + beta * mu * mu) / density;
}

}  // namespace fourpop
