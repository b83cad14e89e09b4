#pragma once
// A collision spec from the command line: a spec file (protobuf JSON of
// fourpop.v1.CollisionSpec) and flags that override its fields. Shared by run, submit, sweep.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"

namespace fourpop::client {

struct SpecFlags {
  std::string spec_file;
  std::optional<double> target_radius_m;
  std::optional<double> projectile_radius_m;
  std::optional<double> target_filling_factor;
  std::optional<double> projectile_filling_factor;
  std::optional<double> velocity_mps;
  std::optional<double> impact_parameter_m;
  std::optional<double> lattice_spacing_m;
  std::optional<double> end_time_s;
  std::optional<std::string> material_preset;
  std::vector<std::string> material_overrides;  // NAME=VALUE, value in the parameter's SI unit
};

// Without --spec, the base spec has the paper's reference filling factor for both bodies and the
// default lattice spacing (the core's kReferenceFillingFactor and kDefaultLatticeSpacing_m,
// fourpop/scenario/collision_spec.hpp); radii, speed and end time must then come from flags.

// Spec files are small; larger input is refused before it is read.
inline constexpr std::uint64_t kMaxSpecFileBytes = 1024 * 1024;

// The content of a spec file: refuses (CommandError, usage) a path that is not a regular file
// (/dev/zero, a FIFO, a directory) and a file over kMaxSpecFileBytes, before reading it.
std::string read_spec_file(const std::string& path);

void add_spec_flags(CLI::App& command, SpecFlags& flags);

// The spec file (if any) with every given flag applied over it. Throws fourpop::SpecError for a
// malformed spec file and CommandError(usage) for a malformed override.
v1::CollisionSpec build_spec(const SpecFlags& flags);

// Applies the flags over `spec` (the part of build_spec after reading the file).
void apply_spec_flags(const SpecFlags& flags, v1::CollisionSpec& spec);

}  // namespace fourpop::client
