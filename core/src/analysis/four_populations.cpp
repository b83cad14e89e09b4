#include "fourpop/analysis/four_populations.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fourpop {
namespace {

// Eigenvalues of the inertia tensor below this fraction of the largest are treated as zero: the
// pseudo-inverse then drops rotation about an axis the particles lie on (2-particle and other
// collinear fragments), whose angular-momentum component is pure round-off.
constexpr double kSingularInertiaRatio = 1e-12;

double population_radius(double mass_kg, double filling_factor_mean, double matrix_density) {
  if (mass_kg <= 0 || filling_factor_mean <= 0) return 0;
  // docs/model.md §6, size: sphere of volume V = M / (φ ρ_s).
  const double volume = mass_kg / (filling_factor_mean * matrix_density);
  return std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
}

class PopulationAccumulator {
 public:
  void add(const FragmentProperties& f) {
    mass_ += f.mass_kg;
    projectile_mass_ += f.projectile_mass_kg;
    mass_filling_ += f.mass_kg * f.filling_factor_mean;
    translational_ += f.translational_energy_j;
    rotational_ += f.rotational_energy_j;
    vibrational_ += f.vibrational_energy_j;
    for (int a = 0; a < 3; ++a) momentum_[a] += f.mass_kg * f.velocity_mps[a];
    particles_ += f.particles;
    ++fragments_;
    filling_min_ = std::min(filling_min_, f.filling_factor_min);
    filling_max_ = std::max(filling_max_, f.filling_factor_max);
  }

  Population result(double matrix_density) const {
    Population p;
    if (fragments_ == 0) return p;
    p.mass_kg = mass_.value();
    p.particles = particles_;
    p.fragments = fragments_;
    p.filling_factor_mean = mass_filling_.value() / p.mass_kg;
    p.filling_factor_min = filling_min_;
    p.filling_factor_max = filling_max_;
    p.translational_energy_j = translational_.value();
    p.rotational_energy_j = rotational_.value();
    p.vibrational_energy_j = vibrational_.value();
    const double px = momentum_[0].value(), py = momentum_[1].value(), pz = momentum_[2].value();
    p.speed_mps = std::sqrt(px * px + py * py + pz * pz) / p.mass_kg;
    p.radius_m = population_radius(p.mass_kg, p.filling_factor_mean, matrix_density);
    p.projectile_fraction = std::clamp(projectile_mass_.value() / p.mass_kg, 0.0, 1.0);
    return p;
  }

 private:
  CompensatedSum mass_, projectile_mass_, mass_filling_, translational_, rotational_, vibrational_;
  CompensatedSum momentum_[3];
  std::uint64_t particles_ = 0, fragments_ = 0;
  double filling_min_ = std::numeric_limits<double>::infinity();
  double filling_max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

FragmentProperties fragment_properties(const ParticleSet& ps,
                                       std::span<const std::uint32_t> members,
                                       const Vec3& frame_velocity_mps,
                                       double matrix_density_kgpm3) {
  if (members.empty()) throw std::invalid_argument("fragment_properties: empty fragment");
  if (!(matrix_density_kgpm3 > 0)) {
    throw std::invalid_argument("fragment_properties: matrix density must be positive");
  }
  FragmentProperties f;
  f.particles = members.size();
  const bool have_ids = ps.id.size() == ps.size();
  const bool have_bodies = ps.body.size() == ps.size();
  f.first_particle_id = std::numeric_limits<std::uint32_t>::max();

  // Positions relative to the first member keep the moments accurate far from the origin.
  const std::uint32_t i0 = members.front();
  const double ox = ps.x[i0], oy = ps.y[i0], oz = ps.z[i0];
  CompensatedSum mass, projectile_mass, mass_filling, mx, my, mz, mvx, mvy, mvz;
  f.filling_factor_min = std::numeric_limits<double>::infinity();
  f.filling_factor_max = -std::numeric_limits<double>::infinity();
  for (const std::uint32_t i : members) {
    const double m = ps.mass[i];
    mass += m;
    if (have_bodies && ps.body[i] == static_cast<std::uint8_t>(BodyId::projectile)) {
      projectile_mass += m;
    }
    const double phi = ps.density[i] / matrix_density_kgpm3;  // docs/model.md §2, φ = ρ/ρ_s
    mass_filling += m * phi;
    f.filling_factor_min = std::min(f.filling_factor_min, phi);
    f.filling_factor_max = std::max(f.filling_factor_max, phi);
    mx += m * (ps.x[i] - ox);
    my += m * (ps.y[i] - oy);
    mz += m * (ps.z[i] - oz);
    mvx += m * ps.vx[i];
    mvy += m * ps.vy[i];
    mvz += m * ps.vz[i];
    f.first_particle_id = std::min(f.first_particle_id, have_ids ? ps.id[i] : i);
  }
  const double total = mass.value();
  if (!(total > 0)) throw std::invalid_argument("fragment_properties: fragment without mass");
  f.mass_kg = total;
  f.projectile_mass_kg = std::min(projectile_mass.value(), total);
  f.filling_factor_mean = mass_filling.value() / total;
  f.centre_of_mass_m = {ox + mx.value() / total, oy + my.value() / total, oz + mz.value() / total};
  const Vec3 v_lab{mvx.value() / total, mvy.value() / total, mvz.value() / total};
  for (int a = 0; a < 3; ++a) f.velocity_mps[a] = v_lab[a] - frame_velocity_mps[a];
  // docs/model.md §6, translational energy ½ M V_cm².
  f.translational_energy_j =
      0.5 * total *
      (f.velocity_mps[0] * f.velocity_mps[0] + f.velocity_mps[1] * f.velocity_mps[1] +
       f.velocity_mps[2] * f.velocity_mps[2]);
  if (members.size() == 1) return f;  // a single particle has translational energy only

  // Kinetic energy about the centre of mass, angular momentum L and inertia tensor I about it.
  const double cx = mx.value() / total, cy = my.value() / total, cz = mz.value() / total;
  CompensatedSum internal_kinetic;
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const std::uint32_t i : members) {
    const double m = ps.mass[i];
    const Eigen::Vector3d r(ps.x[i] - ox - cx, ps.y[i] - oy - cy, ps.z[i] - oz - cz);
    const Eigen::Vector3d u(ps.vx[i] - v_lab[0], ps.vy[i] - v_lab[1], ps.vz[i] - v_lab[2]);
    internal_kinetic += 0.5 * m * u.squaredNorm();
    angular_momentum += m * r.cross(u);
    inertia += m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  // docs/model.md §6, rotational energy ½ Lᵀ I⁻¹ L, as a pseudo-inverse when I is singular.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  const Eigen::Vector3d lambda = eigen.eigenvalues();
  const Eigen::Vector3d l_axes = eigen.eigenvectors().transpose() * angular_momentum;
  const double lambda_max = lambda.cwiseAbs().maxCoeff();
  double rotational = 0;
  for (int k = 0; k < 3; ++k) {
    if (lambda[k] > kSingularInertiaRatio * lambda_max) {
      rotational += 0.5 * l_axes[k] * l_axes[k] / lambda[k];
    } else {
      f.inertia_singular = true;
    }
  }
  // docs/model.md §6, vibrational = internal kinetic − rotational. ½LᵀI⁻¹L never exceeds the
  // internal kinetic energy (it is the energy of the best-fitting rigid rotation), so a negative
  // difference is round-off: clamp it, keeping their sum exact.
  const double internal = internal_kinetic.value();
  rotational = std::clamp(rotational, 0.0, internal);
  f.rotational_energy_j = rotational;
  f.vibrational_energy_j = internal - rotational;
  return f;
}

PopulationAnalysis four_populations(const ParticleSet& particles, const FragmentLabels& labels,
                                    const Vec3& frame_velocity_mps, double matrix_density_kgpm3) {
  if (labels.fragment.size() != particles.size()) {
    throw std::invalid_argument("four_populations: labels do not match the particle set");
  }
  PopulationAnalysis result;
  result.members = fragment_members(labels);
  result.fragments.reserve(labels.count);
  for (std::uint32_t f = 0; f < labels.count; ++f) {
    FragmentProperties p = fragment_properties(particles, result.members.of(f), frame_velocity_mps,
                                               matrix_density_kgpm3);
    p.label = f;
    result.fragments.push_back(p);
  }
  // docs/model.md §6: sorted by fragment mass; ties broken so the order never depends on storage.
  std::sort(result.fragments.begin(), result.fragments.end(),
            [](const FragmentProperties& a, const FragmentProperties& b) {
              if (a.mass_kg != b.mass_kg) return a.mass_kg > b.mass_kg;
              if (a.particles != b.particles) return a.particles > b.particles;
              if (a.first_particle_id != b.first_particle_id) {
                return a.first_particle_id < b.first_particle_id;
              }
              return a.label < b.label;
            });

  PopulationAccumulator largest, second, power_law, sub_resolution;
  result.kind.resize(result.fragments.size());
  for (std::size_t k = 0; k < result.fragments.size(); ++k) {
    const FragmentProperties& f = result.fragments[k];
    PopulationKind kind;
    if (k == 0) {
      kind = PopulationKind::largest;  // index 1 of the model, whatever its size
    } else if (f.particles < 2) {
      kind = PopulationKind::sub_resolution;
    } else if (k == 1) {
      kind = PopulationKind::second;
    } else {
      kind = PopulationKind::power_law;
    }
    result.kind[k] = kind;
    switch (kind) {
      case PopulationKind::largest:
        largest.add(f);
        break;
      case PopulationKind::second:
        second.add(f);
        break;
      case PopulationKind::power_law:
        power_law.add(f);
        break;
      case PopulationKind::sub_resolution:
        sub_resolution.add(f);
        break;
    }
  }
  result.largest = largest.result(matrix_density_kgpm3);
  result.second = second.result(matrix_density_kgpm3);
  result.power_law = power_law.result(matrix_density_kgpm3);
  result.sub_resolution = sub_resolution.result(matrix_density_kgpm3);
  return result;
}

std::vector<FragmentRecord> fragment_records(const PopulationAnalysis& populations) {
  std::vector<FragmentRecord> records;
  for (const FragmentProperties& f : populations.fragments) {
    if (f.particles < 2) continue;
    FragmentRecord r;
    r.mass_kg = f.mass_kg;
    r.particles = f.particles;
    r.filling_factor_mean = f.filling_factor_mean;
    r.velocity_mps = f.velocity_mps;
    r.translational_energy_j = f.translational_energy_j;
    r.rotational_energy_j = f.rotational_energy_j;
    r.vibrational_energy_j = f.vibrational_energy_j;
    r.projectile_fraction = f.projectile_mass_kg / f.mass_kg;
    records.push_back(r);
  }
  return records;
}

FillingFactorHistogram power_law_filling_factor_histogram(const ParticleSet& particles,
                                                          const PopulationAnalysis& populations,
                                                          double matrix_density_kgpm3,
                                                          double bin_width) {
  if (!(bin_width > 0)) throw std::invalid_argument("histogram bin width must be positive");
  FillingFactorHistogram histogram;
  histogram.bin_width = bin_width;
  if (populations.power_law.fragments == 0) return histogram;
  const double phi_min = populations.power_law.filling_factor_min;
  const double phi_max = populations.power_law.filling_factor_max;
  const double first = std::floor(phi_min / bin_width);
  histogram.lower_edge = first * bin_width;
  const auto bins = static_cast<std::size_t>(std::floor(phi_max / bin_width) - first) + 1;
  std::vector<CompensatedSum> mass(bins);
  for (std::size_t k = 0; k < populations.fragments.size(); ++k) {
    if (populations.kind[k] != PopulationKind::power_law) continue;
    for (const std::uint32_t i : populations.members.of(populations.fragments[k].label)) {
      const double phi = particles.density[i] / matrix_density_kgpm3;
      const auto bin = static_cast<std::size_t>(
          std::clamp(std::floor(phi / bin_width) - first, 0.0, static_cast<double>(bins - 1)));
      mass[bin] += particles.mass[i];
    }
  }
  histogram.mass_kg.reserve(bins);
  for (const auto& m : mass) histogram.mass_kg.push_back(m.value());
  return histogram;
}

}  // namespace fourpop
