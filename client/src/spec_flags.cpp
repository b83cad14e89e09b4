#include "spec_flags.hpp"

#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "connection.hpp"
#include "exit_codes.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "numbers.hpp"

namespace fourpop::client {

std::string read_spec_file(const std::string& path) {
  // Checked before reading: /dev/zero or a FIFO would otherwise be read forever, and a
  // huge file would be held in memory whole only to be refused by the parser.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw CommandError(ExitCode::usage, "cannot read spec file '" + path + "'");
  if (!S_ISREG(info.st_mode))
    throw CommandError(
        ExitCode::usage,
        "spec file '" + path + "' is not a regular file (a device, FIFO or directory)");
  const auto too_large = [&](const std::string& size) {
    return CommandError(ExitCode::usage, "spec file '" + path + "' is " + size +
                                             "; a spec file may have at most " +
                                             std::to_string(kMaxSpecFileBytes) + " bytes (1 MiB)");
  };
  if (static_cast<std::uint64_t>(info.st_size) > kMaxSpecFileBytes)
    throw too_large(std::to_string(info.st_size) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(ExitCode::usage, "cannot read spec file '" + path + "'");
  // Read at most one byte beyond the cap: the file may grow between stat and read.
  std::string content(kMaxSpecFileBytes + 1, '\0');
  in.read(content.data(), static_cast<std::streamsize>(content.size()));
  content.resize(static_cast<std::size_t>(in.gcount()));
  if (content.size() > kMaxSpecFileBytes) throw too_large("larger than that now");
  return content;
}

void add_spec_flags(CLI::App& command, SpecFlags& flags) {
  command
      .add_option("--spec", flags.spec_file,
                  "spec file: protobuf JSON of fourpop.v1.CollisionSpec (flags override it)")
      ->check(CLI::ExistingFile);
  command.add_option("--target-radius", flags.target_radius_m, "target radius r_t, m")
      ->check(decimal_number());
  command.add_option("--projectile-radius", flags.projectile_radius_m, "projectile radius r_p, m")
      ->check(decimal_number());
  command
      .add_option("--target-phi", flags.target_filling_factor,
                  "target filling factor φ_t (default 0.35 without --spec)")
      ->check(decimal_number());
  command
      .add_option("--projectile-phi", flags.projectile_filling_factor,
                  "projectile filling factor φ_p (default 0.35 without --spec)")
      ->check(decimal_number());
  command.add_option("--velocity", flags.velocity_mps, "relative speed v0, m/s")
      ->check(decimal_number());
  command
      .add_option("--impact-parameter", flags.impact_parameter_m,
                  "impact parameter b (offset along y), m")
      ->check(decimal_number());
  command
      .add_option("--spacing", flags.lattice_spacing_m,
                  "lattice spacing Δx, m (default 0.0026 without --spec)")
      ->check(decimal_number());
  command.add_option("--end-time", flags.end_time_s, "simulated end time, s")
      ->check(decimal_number());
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
  if (flags.lattice_spacing_m) {
    // An explicit 0 is not "the default": refuse it here as the daemon would.
    if (!(*flags.lattice_spacing_m > 0)) {
      std::ostringstream message;
      message << "--spacing: value " << *flags.lattice_spacing_m
              << " is not a lattice spacing; give Δx > 0 in m (e.g. 0.0026) or leave the flag "
                 "out for the default";
      throw CommandError(ExitCode::usage, message.str());
    }
    spec.set_lattice_spacing_m(*flags.lattice_spacing_m);
  }
  if (flags.end_time_s) spec.set_end_time_s(*flags.end_time_s);
  if (flags.material_preset) spec.mutable_material()->set_preset(*flags.material_preset);
  for (const auto& assignment : flags.material_overrides) {
    const auto equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0)
      throw CommandError(ExitCode::usage,
                         "--material-override '" + shorten_for_message(assignment) +
                             "' is not NAME=VALUE (e.g. bulk_modulus_rbd_pa=4500)");
    const std::string name = assignment.substr(0, equals);
    (*spec.mutable_material()->mutable_overrides())[name] = parse_decimal_or_throw(
        assignment.substr(equals + 1), "--material-override " + shorten_for_message(name));
  }
}

v1::CollisionSpec build_spec(const SpecFlags& flags) {
  v1::CollisionSpec spec;
  if (!flags.spec_file.empty()) {
    spec = api::spec_from_json(read_spec_file(flags.spec_file));
  } else {
    spec.mutable_target()->set_filling_factor(kReferenceFillingFactor);
    spec.mutable_projectile()->set_filling_factor(kReferenceFillingFactor);
    spec.set_lattice_spacing_m(kDefaultLatticeSpacing_m);
  }
  apply_spec_flags(flags, spec);
  return spec;
}

}  // namespace fourpop::client
