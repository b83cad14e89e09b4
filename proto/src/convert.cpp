#include "fourpop/api/convert.hpp"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fourpop/analysis/settling.hpp"
#include "fourpop/api/strict_json.hpp"
#include "fourpop/error.hpp"
#include "fourpop/material/material_parameters.hpp"

namespace fourpop::api {
namespace {

Vec3 from_proto(const v1::Vector3& v) {
  return {v.x(), v.y(), v.z()};
}

void to_proto(const Vec3& v, v1::Vector3* out) {
  out->set_x(v[0]);
  out->set_y(v[1]);
  out->set_z(v[2]);
}

BodySpec from_proto(const v1::Body& body) {
  BodySpec out;
  out.radius_m = body.radius_m();
  out.filling_factor = body.filling_factor();
  if (body.has_angular_velocity_radps())
    out.angular_velocity_radps = from_proto(body.angular_velocity_radps());
  return out;
}

void to_proto(const BodySpec& body, v1::Body* out) {
  out->set_radius_m(body.radius_m);
  out->set_filling_factor(body.filling_factor);
  to_proto(body.angular_velocity_radps, out->mutable_angular_velocity_radps());
}

Numerics from_proto(const v1::Numerics& n) {
  Numerics out;  // unset fields keep the core's defaults
  if (n.has_kernel()) out.kernel = kernel_from_name(n.kernel());
  if (n.has_smoothing_length_factor()) out.smoothing_length_factor = n.smoothing_length_factor();
  if (n.has_viscosity_alpha()) out.viscosity_alpha = n.viscosity_alpha();
  if (n.has_viscosity_beta()) out.viscosity_beta = n.viscosity_beta();
  if (n.has_tensile_correction()) out.tensile_correction = n.tensile_correction();
  if (n.has_tensile_correction_scope())
    out.tensile_correction_scope = tensile_correction_scope_from_name(n.tensile_correction_scope());
  if (n.has_tensile_epsilon()) out.tensile_epsilon = n.tensile_epsilon();
  if (n.has_tensile_exponent()) out.tensile_exponent = n.tensile_exponent();
  if (n.has_kernel_gradient_correction())
    out.kernel_gradient_correction = n.kernel_gradient_correction();
  if (n.has_courant_factor()) out.courant_factor = n.courant_factor();
  if (n.has_removal_radius_m()) out.removal_radius_m = n.removal_radius_m();
  if (n.has_linking_length_factor()) out.linking_length_factor = n.linking_length_factor();
  if (n.has_threads()) out.threads = n.threads();
  if (n.has_min_time_step_s()) out.min_time_step_s = n.min_time_step_s();
  if (n.has_max_relative_change()) out.max_relative_change = n.max_relative_change();
  if (n.has_max_stress_change()) out.max_stress_change = n.max_stress_change();
  if (n.has_von_mises_rule()) out.von_mises_rule = von_mises_rule_from_name(n.von_mises_rule());
  if (n.has_viscosity_switch())
    out.viscosity_switch = viscosity_switch_from_name(n.viscosity_switch());
  if (n.has_viscosity_signal_speed())
    out.viscosity_signal_speed = viscosity_signal_speed_from_name(n.viscosity_signal_speed());
  if (n.has_tensile_failure_strain()) out.tensile_failure_strain = n.tensile_failure_strain();
  if (n.has_tensile_failure_opening_m())
    out.tensile_failure_opening_m = n.tensile_failure_opening_m();
  if (n.has_tensile_failure_healing())
    out.tensile_failure_healing = tensile_failure_healing_from_name(n.tensile_failure_healing());
  if (n.has_tensile_failure())
    out.tensile_failure = tensile_failure_criterion_from_name(n.tensile_failure());
  if (n.has_contact_tensile_fraction()) out.contact_tensile_fraction = n.contact_tensile_fraction();
  if (n.has_settling_window_crossings())
    out.settling_window_crossings = n.settling_window_crossings();
  if (n.has_settling_minimum_crossings())
    out.settling_minimum_crossings = n.settling_minimum_crossings();
  if (n.has_settling_checks_per_window())
    out.settling_checks_per_window = n.settling_checks_per_window();
  if (n.has_settling_mass_tolerance()) out.settling_mass_tolerance = n.settling_mass_tolerance();
  if (n.has_settling_speed_tolerance()) out.settling_speed_tolerance = n.settling_speed_tolerance();
  return out;
}

void to_proto(const Numerics& n, v1::Numerics* out) {
  out->set_kernel(kernel_name(n.kernel));
  out->set_smoothing_length_factor(n.smoothing_length_factor);
  out->set_viscosity_alpha(n.viscosity_alpha);
  out->set_viscosity_beta(n.viscosity_beta);
  out->set_tensile_correction(n.tensile_correction);
  out->set_tensile_correction_scope(tensile_correction_scope_name(n.tensile_correction_scope));
  out->set_tensile_epsilon(n.tensile_epsilon);
  out->set_tensile_exponent(n.tensile_exponent);
  out->set_kernel_gradient_correction(n.kernel_gradient_correction);
  out->set_courant_factor(n.courant_factor);
  out->set_removal_radius_m(n.removal_radius_m);
  out->set_linking_length_factor(n.linking_length_factor);
  out->set_threads(n.threads);
  out->set_min_time_step_s(n.min_time_step_s);
  out->set_max_relative_change(n.max_relative_change);
  out->set_max_stress_change(n.max_stress_change);
  out->set_von_mises_rule(von_mises_rule_name(n.von_mises_rule));
  out->set_viscosity_switch(viscosity_switch_name(n.viscosity_switch));
  out->set_viscosity_signal_speed(viscosity_signal_speed_name(n.viscosity_signal_speed));
  out->set_tensile_failure(tensile_failure_criterion_name(n.tensile_failure));
  if (n.tensile_failure_strain) out->set_tensile_failure_strain(*n.tensile_failure_strain);
  out->set_tensile_failure_opening_m(n.tensile_failure_opening_m);
  out->set_tensile_failure_healing(tensile_failure_healing_name(n.tensile_failure_healing));
  out->set_contact_tensile_fraction(n.contact_tensile_fraction);
  out->set_settling_window_crossings(n.settling_window_crossings);
  out->set_settling_minimum_crossings(n.settling_minimum_crossings);
  out->set_settling_checks_per_window(n.settling_checks_per_window);
  out->set_settling_mass_tolerance(n.settling_mass_tolerance);
  out->set_settling_speed_tolerance(n.settling_speed_tolerance);
}

void to_proto(const Population& p, v1::Population* out) {
  out->set_mass_kg(p.mass_kg);
  out->set_particles(p.particles);
  out->set_fragments(p.fragments);
  out->set_filling_factor_mean(p.filling_factor_mean);
  out->set_filling_factor_min(p.filling_factor_min);
  out->set_filling_factor_max(p.filling_factor_max);
  out->set_translational_energy_j(p.translational_energy_j);
  out->set_rotational_energy_j(p.rotational_energy_j);
  out->set_vibrational_energy_j(p.vibrational_energy_j);
  out->set_speed_mps(p.speed_mps);
  out->set_radius_m(p.radius_m);
  out->set_projectile_fraction(p.projectile_fraction);
}

v1::BroadClass to_proto(BroadClass c) {
  switch (c) {
    case BroadClass::sticking:
      return v1::STICKING;
    case BroadClass::bouncing:
      return v1::BOUNCING;
    case BroadClass::fragmentation:
      return v1::FRAGMENTATION;
    case BroadClass::unresolved:
      return v1::UNRESOLVED;
    case BroadClass::unspecified:
      break;
  }
  return v1::BROAD_CLASS_UNSPECIFIED;
}

v1::GuttlerType to_proto(GuttlerType t) {
  switch (t) {
    case GuttlerType::s1_s3:
      return v1::S1_S3;
    case GuttlerType::s4:
      return v1::S4;
    case GuttlerType::b1:
      return v1::B1;
    case GuttlerType::b2:
      return v1::B2;
    case GuttlerType::f1:
      return v1::F1;
    case GuttlerType::f2:
      return v1::F2;
    case GuttlerType::f3:
      return v1::F3;
    case GuttlerType::sticking_fragmentation_transition:
      return v1::STICKING_FRAGMENTATION_TRANSITION;
    case GuttlerType::bouncing_fragmentation_transition:
      return v1::BOUNCING_FRAGMENTATION_TRANSITION;
    case GuttlerType::unspecified:
      break;
  }
  return v1::GUTTLER_TYPE_UNSPECIFIED;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// protobuf's JSON parser reads "-0.0" and "-0e9" as -0.0 but "-0" (what its printer writes for
// -0.0) as +0.0, so a spec with a negative zero changed on a JSON round trip and got a second
// canonical identity (found by the spec JSON fuzzer). Zero is zero: every double becomes +0.0.
void clear_negative_zeros(google::protobuf::Message& message) {
  const auto* descriptor = message.GetDescriptor();
  const auto* reflection = message.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const auto* field = descriptor->field(i);
    if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE) {
      if (field->is_repeated()) {
        for (int j = 0; j < reflection->FieldSize(message, field); ++j)
          if (reflection->GetRepeatedDouble(message, field, j) == 0.0)
            reflection->SetRepeatedDouble(&message, field, j, 0.0);
      } else if (reflection->HasField(message, field) &&
                 reflection->GetDouble(message, field) == 0.0) {
        reflection->SetDouble(&message, field, 0.0);
      }
    } else if (field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (field->is_repeated()) {  // map entries too
        for (int j = 0; j < reflection->FieldSize(message, field); ++j)
          clear_negative_zeros(*reflection->MutableRepeatedMessage(&message, field, j));
      } else if (reflection->HasField(message, field)) {
        clear_negative_zeros(*reflection->MutableMessage(&message, field));
      }
    }
  }
}

}  // namespace

CollisionSpec from_proto(const v1::CollisionSpec& message) {
  CollisionSpec spec;
  spec.target = from_proto(message.target());
  spec.projectile = from_proto(message.projectile());
  spec.velocity_mps = message.velocity_mps();
  spec.impact_parameter_m = message.impact_parameter_m();
  // Unset means the default (docs/model.md §5: 2.6 mm, the paper's resolution); an explicit 0 is
  // kept so that validate_spec refuses it instead of silently running at 2.6 mm.
  if (message.has_lattice_spacing_m()) spec.lattice_spacing_m = message.lattice_spacing_m();
  // Unset: the automatic cap (analysis/settling.hpp, default_end_time_cap_s).
  if (message.has_end_time_s()) spec.end_time_s = message.end_time_s();
  if (!message.material().preset().empty()) spec.material.preset = message.material().preset();
  for (const auto& [name, value] : message.material().overrides())
    spec.material.overrides[name] = value;
  spec.numerics = from_proto(message.numerics());
  spec.snapshots.directory = message.snapshots().directory();
  spec.snapshots.count = message.snapshots().count();
  return spec;
}

v1::CollisionSpec to_proto(const CollisionSpec& spec) {
  v1::CollisionSpec out;
  to_proto(spec.target, out.mutable_target());
  to_proto(spec.projectile, out.mutable_projectile());
  out.set_velocity_mps(spec.velocity_mps);
  out.set_impact_parameter_m(spec.impact_parameter_m);
  out.set_lattice_spacing_m(spec.lattice_spacing_m);
  if (spec.end_time_s) out.set_end_time_s(*spec.end_time_s);
  out.mutable_material()->set_preset(spec.material.preset);
  for (const auto& [name, value] : spec.material.overrides)
    (*out.mutable_material()->mutable_overrides())[name] = value;
  to_proto(spec.numerics, out.mutable_numerics());
  if (!spec.snapshots.directory.empty() || spec.snapshots.count > 0) {
    out.mutable_snapshots()->set_directory(spec.snapshots.directory);
    out.mutable_snapshots()->set_count(spec.snapshots.count);
  }
  return out;
}

v1::Progress to_proto(const SimulationProgress& p) {
  v1::Progress out;
  out.set_simulated_time_s(p.simulated_time_s);
  out.set_end_time_s(p.end_time_s);
  out.set_step(p.step);
  out.set_particles(p.particles);
  out.set_eta_s(std::isfinite(p.eta_s) ? p.eta_s : 0.0);
  out.set_settling(p.settling);
  if (p.end_time_s > 0) out.set_fraction(std::clamp(p.simulated_time_s / p.end_time_s, 0.0, 1.0));
  return out;
}

v1::Outcome to_proto(const Outcome& o) {
  v1::Outcome out;
  *out.mutable_spec() = to_proto(o.spec);
  to_proto(o.largest, out.mutable_largest());
  to_proto(o.second, out.mutable_second());
  to_proto(o.power_law, out.mutable_power_law());
  to_proto(o.sub_resolution, out.mutable_sub_resolution());

  auto* fit = out.mutable_power_law_fit();
  fit->set_kappa(o.power_law_fit.kappa);
  fit->set_mu_pw(o.power_law_fit.mu_pw);
  fit->set_fit_min_mass_kg(o.power_law_fit.fit_min_mass_kg);
  fit->set_fit_max_mass_kg(o.power_law_fit.fit_max_mass_kg);
  fit->set_fit_points(o.power_law_fit.fit_points);
  fit->set_r_squared(o.power_law_fit.r_squared);
  fit->set_valid(o.power_law_fit.valid);
  for (double m : o.power_law_fit.fragment_masses_kg) fit->add_fragment_masses_kg(m);

  auto* histogram = out.mutable_power_law_filling_factor();
  histogram->set_bin_width(o.power_law_filling_factor.bin_width);
  histogram->set_lower_edge(o.power_law_filling_factor.lower_edge);
  for (double m : o.power_law_filling_factor.mass_kg) histogram->add_mass_kg(m);

  auto* c = out.mutable_classification();
  c->set_broad(to_proto(o.classification.broad));
  c->set_guttler(to_proto(o.classification.guttler));
  c->set_transition(o.classification.transition);
  c->set_mass_tolerance(o.classification.mass_tolerance);
  c->set_max_ejected_particles(o.classification.max_ejected_particles);
  c->set_debris_mass_tolerance(o.classification.debris_mass_tolerance);
  c->set_reason(o.classification.reason);
  c->set_erosion_mass_fraction(o.classification.erosion_mass_fraction);
  c->set_accretion_fraction(o.classification.accretion_fraction);

  auto* e = out.mutable_energy();
  e->set_initial_j(o.energy.initial_j);
  e->set_final_j(o.energy.final_j);
  e->set_dissipated_j(o.energy.dissipated_j);
  e->set_lab_initial_j(o.energy.lab_initial_j);
  e->set_lab_final_j(o.energy.lab_final_j);
  e->set_lab_dissipated_j(o.energy.lab_dissipated_j);
  e->set_removed_j(o.energy.removed_j);

  out.set_removed_mass_kg(o.removed_mass_kg);
  out.mutable_mass_transfer()->set_projectile_mass_in_largest_kg(
      o.mass_transfer.projectile_mass_in_largest_kg);
  out.mutable_mass_transfer()->set_target_mass_in_second_kg(
      o.mass_transfer.target_mass_in_second_kg);

  auto* initial = out.mutable_initial();
  initial->set_target_mass_kg(o.initial.target_mass_kg);
  initial->set_projectile_mass_kg(o.initial.projectile_mass_kg);
  initial->set_target_particles(o.initial.target_particles);
  initial->set_projectile_particles(o.initial.projectile_particles);

  auto* d = out.mutable_diagnostics();
  d->set_steps(o.diagnostics.steps);
  d->set_rejected_steps(o.diagnostics.rejected_steps);
  d->set_simulated_time_s(o.diagnostics.simulated_time_s);
  d->set_wall_time_s(o.diagnostics.wall_time_s);
  d->set_particles(o.final_particles);
  d->set_removed_particles(o.diagnostics.removed_particles);
  d->set_linear_momentum_error(o.diagnostics.linear_momentum_error);
  d->set_angular_momentum_error(o.diagnostics.angular_momentum_error);
  d->set_min_time_step_s(o.diagnostics.min_time_step_s);
  d->set_particle_steps_per_s(o.diagnostics.particle_steps_per_s);
  d->set_threads(o.diagnostics.threads);
  d->set_neighbour_time_s(o.diagnostics.neighbour_time_s);
  d->set_force_time_s(o.diagnostics.force_time_s);
  d->set_material_time_s(o.diagnostics.material_time_s);
  d->set_integration_time_s(o.diagnostics.integration_time_s);
  d->set_mean_neighbours(o.diagnostics.mean_neighbours);
  d->set_mean_time_step_s(o.diagnostics.mean_time_step_s);
  d->set_mean_courant_time_step_s(o.diagnostics.mean_courant_time_step_s);
  for (const auto& [limiter, steps] : o.diagnostics.steps_by_limiter)
    (*d->mutable_steps_by_limiter())[limiter] = steps;
  d->set_viscous_dissipation_j(o.diagnostics.viscous_dissipation_j);
  d->set_compaction_dissipation_j(o.diagnostics.compaction_dissipation_j);
  d->set_expansion_dissipation_j(o.diagnostics.expansion_dissipation_j);
  d->set_von_mises_dissipation_j(o.diagnostics.von_mises_dissipation_j);
  d->set_elastic_residual_j(o.diagnostics.elastic_residual_j);
  d->set_artificial_stress_work_j(o.diagnostics.artificial_stress_work_j);
  d->set_stored_elastic_energy_j(o.diagnostics.stored_elastic_energy_j);
  d->set_stress_work_residual_j(o.diagnostics.stress_work_residual_j);
  d->set_energy_budget_error_j(o.diagnostics.energy_budget_error_j);
  d->set_restitution(o.diagnostics.restitution);
  d->set_peak_restitution(o.diagnostics.peak_restitution);
  for (const auto& [time, restitution] : o.diagnostics.restitution_history) {
    auto* sample = d->add_restitution_history();
    sample->set_time_s(time);
    sample->set_restitution(restitution);
  }
  for (const ContactSample& c : o.diagnostics.contact_history) {
    auto* sample = d->add_contact_history();
    sample->set_time_s(c.time_s);
    sample->set_neck_particles(c.neck_particles);
    sample->set_min_pressure_over_tensile_strength(c.min_pressure_over_tensile_strength);
    sample->set_max_tension_over_tensile_strength(c.max_tension_over_tensile_strength);
    sample->set_stored_elastic_energy_j(c.stored_elastic_energy_j);
  }
  d->set_neck_min_pressure_over_tensile_strength(
      o.diagnostics.neck_min_pressure_over_tensile_strength);
  d->set_neck_max_tension_over_tensile_strength(
      o.diagnostics.neck_max_tension_over_tensile_strength);
  d->set_peak_stored_elastic_energy_j(o.diagnostics.peak_stored_elastic_energy_j);
  d->set_settling_checks(o.diagnostics.settling_checks);
  d->set_settling_time_s(o.diagnostics.settling_time_s);
  d->set_settling_check_interval_s(o.diagnostics.settling_check_interval_s);
  d->set_settling_window_s(o.diagnostics.settling_window_s);

  out.set_settled(o.settled);
  out.set_settled_time_s(o.settled_time_s);
  switch (o.stop_reason) {
    case StopReason::settled:
      out.set_stop_reason(v1::STOP_SETTLED);
      break;
    case StopReason::cap_reached:
      out.set_stop_reason(v1::STOP_CAP_REACHED);
      break;
    case StopReason::cancelled:
      out.set_stop_reason(v1::STOP_CANCELLED);
      break;
    case StopReason::unspecified:
      out.set_stop_reason(v1::STOP_REASON_UNSPECIFIED);
      break;
  }
  v1::NotSettledReason reason = v1::NOT_SETTLED_REASON_UNSPECIFIED;
  v1::NotSettledReason_Parse(not_settled_reason_name(o.not_settled_reason), &reason);
  out.set_not_settled_reason(reason);
  out.set_end_time_cap_s(o.end_time_cap_s);

  auto* p = out.mutable_provenance();
  p->set_code_version(o.provenance.code_version);
  p->mutable_material()->set_preset(o.provenance.material_preset);
  for (const auto& [name, value] : o.provenance.material)
    (*p->mutable_material()->mutable_values())[name] = value;
  to_proto(o.provenance.numerics, p->mutable_numerics());
  for (const auto& [name, value] : o.provenance.choices) (*p->mutable_choices())[name] = value;
  p->set_canonical_spec(canonical_spec_json(o.spec));
  p->set_created_at(o.provenance.created_at);

  for (const FragmentRecord& f : o.fragments) {
    auto* out_f = out.add_fragments();
    out_f->set_mass_kg(f.mass_kg);
    out_f->set_particles(f.particles);
    out_f->set_filling_factor_mean(f.filling_factor_mean);
    to_proto(f.velocity_mps, out_f->mutable_velocity_mps());
    out_f->set_translational_energy_j(f.translational_energy_j);
    out_f->set_rotational_energy_j(f.rotational_energy_j);
    out_f->set_vibrational_energy_j(f.vibrational_energy_j);
    out_f->set_projectile_fraction(f.projectile_fraction);
  }
  return out;
}

v1::CollisionSpec spec_from_json(const std::string& json) {
  // Trailing commas, duplicate keys, bare NaN and 1e999 and quoted numbers are refused here naming
  // the key, line and column; protobuf's parser would accept the first two and the quoted numbers
  // (hex included) and report a parser excerpt for the rest.
  check_strict_json(json, v1::CollisionSpec::descriptor());
  v1::CollisionSpec spec;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt field must not silently fall back to 0
  const auto status = google::protobuf::util::JsonStringToMessage(json, &spec, options);
  if (!status.ok())
    throw SpecError("spec", "not a valid fourpop.v1.CollisionSpec JSON: " +
                                std::string(status.message()).substr(0, 512));
  clear_negative_zeros(spec);
  return spec;
}

std::string to_json(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;     // snake_case, docs/design.md §6
  options.always_print_primitive_fields = true;  // an absent population prints its zeros
  options.add_whitespace = pretty;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok())
    throw std::runtime_error("JSON serialisation failed: " + std::string(status.message()));
  return out;
}

std::string canonical_spec_json(const CollisionSpec& spec) {
  // Snapshots are output options, not physics: they do not change the run's identity.
  CollisionSpec physics = spec;
  physics.snapshots = {};
  MaterialParameters material = material_preset(physics.material.preset);
  apply_material_overrides(material, physics.material.overrides);
  physics.material.overrides.clear();
  v1::CollisionSpec message = to_proto(physics);
  message.clear_snapshots();
  // Map order in protobuf JSON is not specified, so the resolved material is written by hand
  // in the declaration order.
  std::string out = "{\"spec\":" + to_json(message, false) + ",\"material\":{";
  bool first = true;
  for (const auto& d : material_parameter_declarations()) {
    out +=
        (first ? "\"" : ",\"") + std::string(d.range.name) + "\":" + number(material.*(d.member));
    first = false;
  }
  return out + "}}";
}

}  // namespace fourpop::api
