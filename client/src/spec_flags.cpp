#include "spec_flags.hpp"

#include "connection.hpp"
#include "exit_codes.hpp"
#include "grpc/convert.hpp"

namespace fourpop::client {
namespace {

double parse_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw CommandError(ExitCode::usage, what + ": '" + text + "' is not a number");
  return value;
}

}  // namespace

void add_spec_flags(CLI::App& command, SpecFlags& flags) {
  command.add_option("--spec", flags.spec_file,
                     "spec file: protobuf JSON of fourpop.v1.CollisionSpec (flags override it)")
      ->check(CLI::ExistingFile);
  command.add_option("--target-radius", flags.target_radius_m, "target radius r_t, m");
  command.add_option("--projectile-radius", flags.projectile_radius_m, "projectile radius r_p, m");
  command.add_option("--target-phi", flags.target_filling_factor,
                     "target filling factor φ_t (default 0.35 without --spec)");
  command.add_option("--projectile-phi", flags.projectile_filling_factor,
                     "projectile filling factor φ_p (default 0.35 without --spec)");
  command.add_option("--velocity", flags.velocity_mps, "relative speed v0, m/s");
  command.add_option("--impact-parameter", flags.impact_parameter_m,
                     "impact parameter b (offset along y), m");
  command.add_option("--spacing", flags.lattice_spacing_m,
                     "lattice spacing Δx, m (default 0.0026 without --spec)");
  command.add_option("--end-time", flags.end_time_s, "simulated end time, s");
  command.add_option("--material", flags.material_preset,
                     "material preset (default sio2-geretshauser2010)");
  command.add_option("--material-override", flags.material_overrides,
                     "NAME=VALUE override of one material parameter, SI unit (repeatable)");
}

void apply_spec_flags(const SpecFlags& flags, v1::CollisionSpec& spec) {
  if (flags.target_radius_m) spec.mutable_target()->set_radius_m(*flags.target_radius_m);
  if (flags.projectile_radius_m)
    spec.mutable_projectile()->set_radius_m(*flags.projectile_radius_m);
  if (flags.target_filling_factor)
    spec.mutable_target()->set_filling_factor(*flags.target_filling_factor);
  if (flags.projectile_filling_factor)
    spec.mutable_projectile()->set_filling_factor(*flags.projectile_filling_factor);
  if (flags.velocity_mps) spec.set_velocity_mps(*flags.velocity_mps);
  if (flags.impact_parameter_m) spec.set_impact_parameter_m(*flags.impact_parameter_m);
  if (flags.lattice_spacing_m) spec.set_lattice_spacing_m(*flags.lattice_spacing_m);
  if (flags.end_time_s) spec.set_end_time_s(*flags.end_time_s);
  if (flags.material_preset) spec.mutable_material()->set_preset(*flags.material_preset);
  for (const auto& assignment : flags.material_overrides) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0)
      throw CommandError(ExitCode::usage, "--material-override '" + assignment +
                                              "' is not NAME=VALUE (e.g. bulk_modulus_rbd_pa=4500)");
    const std::string name = assignment.substr(0, equals);
    (*spec.mutable_material()->mutable_overrides())[name] =
        parse_number(assignment.substr(equals + 1), "--material-override " + name);
  }
}

v1::CollisionSpec build_spec(const SpecFlags& flags) {
  v1::CollisionSpec spec;
  if (!flags.spec_file.empty()) {
    spec = api::spec_from_json(read_file_or_throw(flags.spec_file, "spec file"));
  } else {
    spec.mutable_target()->set_filling_factor(kDefaultFillingFactor);
    spec.mutable_projectile()->set_filling_factor(kDefaultFillingFactor);
    spec.set_lattice_spacing_m(kDefaultLatticeSpacing_m);
  }
  apply_spec_flags(flags, spec);
  return spec;
}

}  // namespace fourpop::client
