#include "catalogue/schema.hpp"

#include <initializer_list>
#include <string>
#include <string_view>

#include "catalogue/outcomes.hpp"

namespace fourpop::catalogue {
namespace {

// Two ways to a schema version (docs/design.md §8):
//   - a new catalogue is created at kSchemaVersion in one step (current_schema_sql): the released
//     tables below, but the outcomes table made from the outcome column table;
//   - an older one is brought forward one version at a time: by the released migrations
//     (migration 0, 1, 2, 3), then, for each later version, by adding the outcome columns whose
//     `since` it is.
// Both give the same tables, columns (names, types, order) and indexes; a unit test compares them.
//
// The released schema, in the pieces a new catalogue shares with the migrations. Never edit the
// SQL of a released migration: a new outcome column needs none (its `since` adds it); anything
// else appends a migration.

// Version 1.
constexpr std::string_view kSpecs = R"sql(
-- One row per distinct run description (canonical spec), one indexed column per spec parameter.
CREATE TABLE specs (
  id INTEGER PRIMARY KEY,
  canonical_spec TEXT NOT NULL UNIQUE CHECK (json_valid(canonical_spec)),
  spec_json TEXT NOT NULL CHECK (json_valid(spec_json)),
  target_radius_m REAL NOT NULL CHECK (target_radius_m > 0),
  target_filling_factor REAL NOT NULL CHECK (target_filling_factor > 0 AND target_filling_factor < 1),
  projectile_radius_m REAL NOT NULL CHECK (projectile_radius_m > 0),
  projectile_filling_factor REAL NOT NULL CHECK (projectile_filling_factor > 0 AND projectile_filling_factor < 1),
  velocity_mps REAL NOT NULL CHECK (velocity_mps > 0),
  impact_parameter_m REAL NOT NULL CHECK (impact_parameter_m >= 0),
  lattice_spacing_m REAL NOT NULL CHECK (lattice_spacing_m > 0),
  end_time_s REAL NOT NULL CHECK (end_time_s > 0),
  material_preset TEXT NOT NULL CHECK (length(material_preset) > 0)
) STRICT;
CREATE INDEX specs_target_radius_m ON specs(target_radius_m);
CREATE INDEX specs_target_filling_factor ON specs(target_filling_factor);
CREATE INDEX specs_projectile_radius_m ON specs(projectile_radius_m);
CREATE INDEX specs_projectile_filling_factor ON specs(projectile_filling_factor);
CREATE INDEX specs_velocity_mps ON specs(velocity_mps);
CREATE INDEX specs_impact_parameter_m ON specs(impact_parameter_m);
CREATE INDEX specs_lattice_spacing_m ON specs(lattice_spacing_m);
CREATE INDEX specs_end_time_s ON specs(end_time_s);
CREATE INDEX specs_material_preset ON specs(material_preset);
)sql";

constexpr std::string_view kJobs = R"sql(
-- seq is the submission order (ties of priority run in it); id is what users see.
CREATE TABLE jobs (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE CHECK (length(id) > 0),
  spec_id INTEGER NOT NULL REFERENCES specs(id),
  code_version TEXT NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  priority INTEGER NOT NULL DEFAULT 0,
  sweep_id TEXT CHECK (sweep_id IS NULL OR length(sweep_id) > 0),
  created_at TEXT NOT NULL,
  started_at TEXT,
  finished_at TEXT,
  error TEXT,
  attempts INTEGER NOT NULL DEFAULT 0 CHECK (attempts >= 0),
  progress_simulated_time_s REAL NOT NULL DEFAULT 0 CHECK (progress_simulated_time_s >= 0),
  progress_end_time_s REAL NOT NULL DEFAULT 0 CHECK (progress_end_time_s >= 0),
  progress_step INTEGER NOT NULL DEFAULT 0 CHECK (progress_step >= 0),
  progress_particles INTEGER NOT NULL DEFAULT 0 CHECK (progress_particles >= 0),
  progress_eta_s REAL,
  -- a finished job has a finish time, an unfinished one has none
  CHECK ((state IN ('SUCCEEDED', 'FAILED', 'CANCELLED')) = (finished_at IS NOT NULL)),
  CHECK (state <> 'FAILED' OR error IS NOT NULL),
  CHECK (state <> 'RUNNING' OR (started_at IS NOT NULL AND attempts > 0))
) STRICT;
CREATE INDEX jobs_queue ON jobs(state, priority DESC, seq);
CREATE INDEX jobs_spec ON jobs(spec_id, code_version);
CREATE INDEX jobs_sweep ON jobs(sweep_id);
)sql";

constexpr std::string_view kEvents = R"sql(
-- Every state transition of every job, with its time.
CREATE TABLE events (
  id INTEGER PRIMARY KEY,
  job_id TEXT NOT NULL REFERENCES jobs(id),
  at TEXT NOT NULL,
  from_state TEXT CHECK (from_state IS NULL OR from_state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  to_state TEXT NOT NULL CHECK (to_state IN ('QUEUED', 'RUNNING', 'SUCCEEDED', 'FAILED', 'CANCELLED')),
  reason TEXT NOT NULL
) STRICT;
CREATE INDEX events_job ON events(job_id, id);
)sql";

// Replaced in version 3 (kRebuildOutcomesV3); a new catalogue makes it from the column table.
constexpr std::string_view kOutcomesV1 = R"sql(
-- The four-population record of a SUCCEEDED job: one column per quantity, plus the whole
-- outcome as protobuf JSON for export.
CREATE TABLE outcomes (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  largest_mass_kg REAL NOT NULL CHECK (largest_mass_kg >= 0),
  largest_particles INTEGER NOT NULL CHECK (largest_particles >= 0),
  largest_fragments INTEGER NOT NULL CHECK (largest_fragments >= 0),
  largest_filling_factor_mean REAL CHECK (largest_filling_factor_mean BETWEEN 0 AND 1),
  largest_filling_factor_min REAL CHECK (largest_filling_factor_min BETWEEN 0 AND 1),
  largest_filling_factor_max REAL CHECK (largest_filling_factor_max BETWEEN 0 AND 1),
  largest_translational_energy_j REAL CHECK (largest_translational_energy_j >= 0),
  largest_rotational_energy_j REAL CHECK (largest_rotational_energy_j >= 0),
  largest_vibrational_energy_j REAL,
  largest_speed_mps REAL CHECK (largest_speed_mps >= 0),
  largest_radius_m REAL CHECK (largest_radius_m >= 0),
  largest_projectile_fraction REAL CHECK (largest_projectile_fraction BETWEEN 0 AND 1),
  second_mass_kg REAL NOT NULL CHECK (second_mass_kg >= 0),
  second_particles INTEGER NOT NULL CHECK (second_particles >= 0),
  second_fragments INTEGER NOT NULL CHECK (second_fragments >= 0),
  second_filling_factor_mean REAL CHECK (second_filling_factor_mean BETWEEN 0 AND 1),
  second_filling_factor_min REAL CHECK (second_filling_factor_min BETWEEN 0 AND 1),
  second_filling_factor_max REAL CHECK (second_filling_factor_max BETWEEN 0 AND 1),
  second_translational_energy_j REAL CHECK (second_translational_energy_j >= 0),
  second_rotational_energy_j REAL CHECK (second_rotational_energy_j >= 0),
  second_vibrational_energy_j REAL,
  second_speed_mps REAL CHECK (second_speed_mps >= 0),
  second_radius_m REAL CHECK (second_radius_m >= 0),
  second_projectile_fraction REAL CHECK (second_projectile_fraction BETWEEN 0 AND 1),
  power_law_mass_kg REAL NOT NULL CHECK (power_law_mass_kg >= 0),
  power_law_particles INTEGER NOT NULL CHECK (power_law_particles >= 0),
  power_law_fragments INTEGER NOT NULL CHECK (power_law_fragments >= 0),
  power_law_filling_factor_mean REAL CHECK (power_law_filling_factor_mean BETWEEN 0 AND 1),
  power_law_filling_factor_min REAL CHECK (power_law_filling_factor_min BETWEEN 0 AND 1),
  power_law_filling_factor_max REAL CHECK (power_law_filling_factor_max BETWEEN 0 AND 1),
  power_law_translational_energy_j REAL CHECK (power_law_translational_energy_j >= 0),
  power_law_rotational_energy_j REAL CHECK (power_law_rotational_energy_j >= 0),
  power_law_vibrational_energy_j REAL,
  power_law_speed_mps REAL CHECK (power_law_speed_mps >= 0),
  power_law_radius_m REAL CHECK (power_law_radius_m >= 0),
  power_law_projectile_fraction REAL CHECK (power_law_projectile_fraction BETWEEN 0 AND 1),
  sub_resolution_mass_kg REAL NOT NULL CHECK (sub_resolution_mass_kg >= 0),
  sub_resolution_particles INTEGER NOT NULL CHECK (sub_resolution_particles >= 0),
  sub_resolution_fragments INTEGER NOT NULL CHECK (sub_resolution_fragments >= 0),
  sub_resolution_filling_factor_mean REAL CHECK (sub_resolution_filling_factor_mean BETWEEN 0 AND 1),
  sub_resolution_filling_factor_min REAL CHECK (sub_resolution_filling_factor_min BETWEEN 0 AND 1),
  sub_resolution_filling_factor_max REAL CHECK (sub_resolution_filling_factor_max BETWEEN 0 AND 1),
  sub_resolution_translational_energy_j REAL CHECK (sub_resolution_translational_energy_j >= 0),
  sub_resolution_rotational_energy_j REAL CHECK (sub_resolution_rotational_energy_j >= 0),
  sub_resolution_vibrational_energy_j REAL,
  sub_resolution_speed_mps REAL CHECK (sub_resolution_speed_mps >= 0),
  sub_resolution_radius_m REAL CHECK (sub_resolution_radius_m >= 0),
  sub_resolution_projectile_fraction REAL CHECK (sub_resolution_projectile_fraction BETWEEN 0 AND 1),
  kappa REAL,
  mu_pw REAL,
  fit_min_mass_kg REAL,
  fit_max_mass_kg REAL,
  fit_points INTEGER NOT NULL CHECK (fit_points >= 0),
  r_squared REAL,
  fit_valid INTEGER NOT NULL CHECK (fit_valid IN (0, 1)),
  broad_class TEXT NOT NULL CHECK (broad_class IN ('BROAD_CLASS_UNSPECIFIED', 'STICKING', 'BOUNCING', 'FRAGMENTATION')),
  guttler_type TEXT NOT NULL CHECK (guttler_type IN ('GUTTLER_TYPE_UNSPECIFIED', 'S1_S3', 'S4', 'B1', 'B2', 'F1', 'F2', 'F3',
                                                     'STICKING_FRAGMENTATION_TRANSITION', 'BOUNCING_FRAGMENTATION_TRANSITION')),
  transition INTEGER NOT NULL CHECK (transition IN (0, 1)),
  classification_reason TEXT NOT NULL,
  energy_initial_j REAL,
  energy_final_j REAL,
  energy_dissipated_j REAL,
  energy_lab_initial_j REAL,
  energy_lab_final_j REAL,
  energy_lab_dissipated_j REAL,
  energy_removed_j REAL,
  removed_mass_kg REAL NOT NULL CHECK (removed_mass_kg >= 0),
  projectile_mass_in_largest_kg REAL CHECK (projectile_mass_in_largest_kg >= 0),
  target_mass_in_second_kg REAL CHECK (target_mass_in_second_kg >= 0),
  target_mass_kg REAL NOT NULL CHECK (target_mass_kg >= 0),
  projectile_mass_kg REAL NOT NULL CHECK (projectile_mass_kg >= 0),
  target_particles INTEGER NOT NULL CHECK (target_particles >= 0),
  projectile_particles INTEGER NOT NULL CHECK (projectile_particles >= 0),
  steps INTEGER NOT NULL CHECK (steps >= 0),
  rejected_steps INTEGER NOT NULL CHECK (rejected_steps >= 0),
  simulated_time_s REAL CHECK (simulated_time_s >= 0),
  wall_time_s REAL CHECK (wall_time_s >= 0),
  final_particles INTEGER NOT NULL CHECK (final_particles >= 0),
  removed_particles INTEGER NOT NULL CHECK (removed_particles >= 0),
  linear_momentum_error REAL,
  angular_momentum_error REAL,
  min_time_step_s REAL,
  particle_steps_per_s REAL,
  threads INTEGER NOT NULL CHECK (threads >= 0),
  outcome_json TEXT NOT NULL CHECK (json_valid(outcome_json)),
  created_at TEXT NOT NULL
) STRICT;
CREATE INDEX outcomes_largest_mass_kg ON outcomes(largest_mass_kg);
CREATE INDEX outcomes_second_mass_kg ON outcomes(second_mass_kg);
CREATE INDEX outcomes_power_law_mass_kg ON outcomes(power_law_mass_kg);
CREATE INDEX outcomes_sub_resolution_mass_kg ON outcomes(sub_resolution_mass_kg);
CREATE INDEX outcomes_kappa ON outcomes(kappa);
CREATE INDEX outcomes_class ON outcomes(broad_class, guttler_type);
)sql";

constexpr std::string_view kFragments = R"sql(
-- Every fragment of two or more particles, by mass rank (0 = most massive).
CREATE TABLE fragments (
  job_id TEXT NOT NULL REFERENCES outcomes(job_id),
  rank INTEGER NOT NULL CHECK (rank >= 0),
  mass_kg REAL NOT NULL CHECK (mass_kg > 0),
  particles INTEGER NOT NULL CHECK (particles >= 2),
  filling_factor_mean REAL CHECK (filling_factor_mean BETWEEN 0 AND 1),
  velocity_x_mps REAL,
  velocity_y_mps REAL,
  velocity_z_mps REAL,
  translational_energy_j REAL,
  rotational_energy_j REAL,
  vibrational_energy_j REAL,
  projectile_fraction REAL CHECK (projectile_fraction BETWEEN 0 AND 1),
  PRIMARY KEY (job_id, rank)
) STRICT, WITHOUT ROWID;
)sql";

constexpr std::string_view kProvenance = R"sql(
-- What made an outcome: the code version and every resolved parameter.
CREATE TABLE provenance (
  job_id TEXT PRIMARY KEY REFERENCES outcomes(job_id),
  code_version TEXT NOT NULL,
  material_preset TEXT NOT NULL,
  material_json TEXT NOT NULL CHECK (json_valid(material_json)),
  numerics_json TEXT NOT NULL CHECK (json_valid(numerics_json)),
  choices_json TEXT NOT NULL CHECK (json_valid(choices_json)),
  canonical_spec TEXT NOT NULL CHECK (json_valid(canonical_spec)),
  created_at TEXT NOT NULL
) STRICT;
)sql";

// Version 2.
constexpr std::string_view kSweeps = R"sql(
-- Version 2: sweeps as their own records. A job may belong to several sweeps (a grid point that
-- duplicates an existing run reuses that job), so membership moves into sweep_jobs; jobs.sweep_id
-- stays as the sweep that created the job.
CREATE TABLE sweeps (
  id TEXT PRIMARY KEY CHECK (length(id) > 0),
  created_at TEXT NOT NULL,
  base_spec_json TEXT NOT NULL CHECK (json_valid(base_spec_json)),
  grid_json TEXT NOT NULL CHECK (json_valid(grid_json)),
  points INTEGER NOT NULL CHECK (points > 0)
) STRICT;
CREATE TABLE sweep_jobs (
  sweep_id TEXT NOT NULL REFERENCES sweeps(id),
  job_id TEXT NOT NULL REFERENCES jobs(id),
  position INTEGER NOT NULL CHECK (position >= 0),
  PRIMARY KEY (sweep_id, job_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX sweep_jobs_job ON sweep_jobs(job_id);
)sql";

constexpr std::string_view kSweepsBackfill = R"sql(
-- Sweeps recorded by version 1 only as jobs.sweep_id: give them a record (their base spec and
-- grid were not kept: the first member's spec and an empty grid stand in).
INSERT INTO sweeps (id, created_at, base_spec_json, grid_json, points)
  SELECT j.sweep_id, min(j.created_at), (SELECT s.spec_json FROM jobs j2 JOIN specs s ON s.id = j2.spec_id
                                          WHERE j2.sweep_id = j.sweep_id ORDER BY j2.seq LIMIT 1),
         '{}', count(*)
  FROM jobs j WHERE j.sweep_id IS NOT NULL GROUP BY j.sweep_id;
INSERT INTO sweep_jobs (sweep_id, job_id, position)
  SELECT sweep_id, id, row_number() OVER (PARTITION BY sweep_id ORDER BY seq) - 1
  FROM jobs WHERE sweep_id IS NOT NULL;
)sql";

// Version 3.
constexpr std::string_view kJobsSettling = R"sql(
-- Version 3: settled outcomes (docs/model.md §8). An outcome records whether it settled, when, why
-- the run stopped and, when the cap came first, why it had not settled; broad_class gains
-- UNRESOLVED. SQLite cannot alter a CHECK, so outcomes is rebuilt; fragments and provenance
-- reference it and are rebuilt with it (foreign keys stay on: children are created against the
-- new table, the old ones dropped before the old parent, then the new tables renamed).
-- Outcomes of version 2 ran to their end time unchecked: stop reason STOP_CAP_REACHED, not settled,
-- no reason (their broad class is kept as it was recorded).
ALTER TABLE jobs ADD COLUMN progress_settling TEXT NOT NULL DEFAULT '';
)sql";

constexpr std::string_view kRebuildOutcomesV3 = R"sql(
CREATE TABLE outcomes_v3 (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  largest_mass_kg REAL NOT NULL CHECK (largest_mass_kg >= 0),
  largest_particles INTEGER NOT NULL CHECK (largest_particles >= 0),
  largest_fragments INTEGER NOT NULL CHECK (largest_fragments >= 0),
  largest_filling_factor_mean REAL CHECK (largest_filling_factor_mean BETWEEN 0 AND 1),
  largest_filling_factor_min REAL CHECK (largest_filling_factor_min BETWEEN 0 AND 1),
  largest_filling_factor_max REAL CHECK (largest_filling_factor_max BETWEEN 0 AND 1),
  largest_translational_energy_j REAL CHECK (largest_translational_energy_j >= 0),
  largest_rotational_energy_j REAL CHECK (largest_rotational_energy_j >= 0),
  largest_vibrational_energy_j REAL,
  largest_speed_mps REAL CHECK (largest_speed_mps >= 0),
  largest_radius_m REAL CHECK (largest_radius_m >= 0),
  largest_projectile_fraction REAL CHECK (largest_projectile_fraction BETWEEN 0 AND 1),
  second_mass_kg REAL NOT NULL CHECK (second_mass_kg >= 0),
  second_particles INTEGER NOT NULL CHECK (second_particles >= 0),
  second_fragments INTEGER NOT NULL CHECK (second_fragments >= 0),
  second_filling_factor_mean REAL CHECK (second_filling_factor_mean BETWEEN 0 AND 1),
  second_filling_factor_min REAL CHECK (second_filling_factor_min BETWEEN 0 AND 1),
  second_filling_factor_max REAL CHECK (second_filling_factor_max BETWEEN 0 AND 1),
  second_translational_energy_j REAL CHECK (second_translational_energy_j >= 0),
  second_rotational_energy_j REAL CHECK (second_rotational_energy_j >= 0),
  second_vibrational_energy_j REAL,
  second_speed_mps REAL CHECK (second_speed_mps >= 0),
  second_radius_m REAL CHECK (second_radius_m >= 0),
  second_projectile_fraction REAL CHECK (second_projectile_fraction BETWEEN 0 AND 1),
  power_law_mass_kg REAL NOT NULL CHECK (power_law_mass_kg >= 0),
  power_law_particles INTEGER NOT NULL CHECK (power_law_particles >= 0),
  power_law_fragments INTEGER NOT NULL CHECK (power_law_fragments >= 0),
  power_law_filling_factor_mean REAL CHECK (power_law_filling_factor_mean BETWEEN 0 AND 1),
  power_law_filling_factor_min REAL CHECK (power_law_filling_factor_min BETWEEN 0 AND 1),
  power_law_filling_factor_max REAL CHECK (power_law_filling_factor_max BETWEEN 0 AND 1),
  power_law_translational_energy_j REAL CHECK (power_law_translational_energy_j >= 0),
  power_law_rotational_energy_j REAL CHECK (power_law_rotational_energy_j >= 0),
  power_law_vibrational_energy_j REAL,
  power_law_speed_mps REAL CHECK (power_law_speed_mps >= 0),
  power_law_radius_m REAL CHECK (power_law_radius_m >= 0),
  power_law_projectile_fraction REAL CHECK (power_law_projectile_fraction BETWEEN 0 AND 1),
  sub_resolution_mass_kg REAL NOT NULL CHECK (sub_resolution_mass_kg >= 0),
  sub_resolution_particles INTEGER NOT NULL CHECK (sub_resolution_particles >= 0),
  sub_resolution_fragments INTEGER NOT NULL CHECK (sub_resolution_fragments >= 0),
  sub_resolution_filling_factor_mean REAL CHECK (sub_resolution_filling_factor_mean BETWEEN 0 AND 1),
  sub_resolution_filling_factor_min REAL CHECK (sub_resolution_filling_factor_min BETWEEN 0 AND 1),
  sub_resolution_filling_factor_max REAL CHECK (sub_resolution_filling_factor_max BETWEEN 0 AND 1),
  sub_resolution_translational_energy_j REAL CHECK (sub_resolution_translational_energy_j >= 0),
  sub_resolution_rotational_energy_j REAL CHECK (sub_resolution_rotational_energy_j >= 0),
  sub_resolution_vibrational_energy_j REAL,
  sub_resolution_speed_mps REAL CHECK (sub_resolution_speed_mps >= 0),
  sub_resolution_radius_m REAL CHECK (sub_resolution_radius_m >= 0),
  sub_resolution_projectile_fraction REAL CHECK (sub_resolution_projectile_fraction BETWEEN 0 AND 1),
  kappa REAL,
  mu_pw REAL,
  fit_min_mass_kg REAL,
  fit_max_mass_kg REAL,
  fit_points INTEGER NOT NULL CHECK (fit_points >= 0),
  r_squared REAL,
  fit_valid INTEGER NOT NULL CHECK (fit_valid IN (0, 1)),
  broad_class TEXT NOT NULL CHECK (broad_class IN ('BROAD_CLASS_UNSPECIFIED', 'STICKING', 'BOUNCING', 'FRAGMENTATION', 'UNRESOLVED')),
  guttler_type TEXT NOT NULL CHECK (guttler_type IN ('GUTTLER_TYPE_UNSPECIFIED', 'S1_S3', 'S4', 'B1', 'B2', 'F1', 'F2', 'F3',
                                                     'STICKING_FRAGMENTATION_TRANSITION', 'BOUNCING_FRAGMENTATION_TRANSITION')),
  transition INTEGER NOT NULL CHECK (transition IN (0, 1)),
  classification_reason TEXT NOT NULL,
  energy_initial_j REAL,
  energy_final_j REAL,
  energy_dissipated_j REAL,
  energy_lab_initial_j REAL,
  energy_lab_final_j REAL,
  energy_lab_dissipated_j REAL,
  energy_removed_j REAL,
  removed_mass_kg REAL NOT NULL CHECK (removed_mass_kg >= 0),
  projectile_mass_in_largest_kg REAL CHECK (projectile_mass_in_largest_kg >= 0),
  target_mass_in_second_kg REAL CHECK (target_mass_in_second_kg >= 0),
  target_mass_kg REAL NOT NULL CHECK (target_mass_kg >= 0),
  projectile_mass_kg REAL NOT NULL CHECK (projectile_mass_kg >= 0),
  target_particles INTEGER NOT NULL CHECK (target_particles >= 0),
  projectile_particles INTEGER NOT NULL CHECK (projectile_particles >= 0),
  steps INTEGER NOT NULL CHECK (steps >= 0),
  rejected_steps INTEGER NOT NULL CHECK (rejected_steps >= 0),
  simulated_time_s REAL CHECK (simulated_time_s >= 0),
  wall_time_s REAL CHECK (wall_time_s >= 0),
  final_particles INTEGER NOT NULL CHECK (final_particles >= 0),
  removed_particles INTEGER NOT NULL CHECK (removed_particles >= 0),
  linear_momentum_error REAL,
  angular_momentum_error REAL,
  min_time_step_s REAL,
  particle_steps_per_s REAL,
  threads INTEGER NOT NULL CHECK (threads >= 0),
  outcome_json TEXT NOT NULL CHECK (json_valid(outcome_json)),
  created_at TEXT NOT NULL,
  settled INTEGER NOT NULL DEFAULT 0 CHECK (settled IN (0, 1)),
  settled_time_s REAL CHECK (settled_time_s >= 0),
  stop_reason TEXT NOT NULL DEFAULT 'STOP_REASON_UNSPECIFIED'
    CHECK (stop_reason IN ('STOP_REASON_UNSPECIFIED', 'STOP_SETTLED', 'STOP_CAP_REACHED', 'STOP_CANCELLED')),
  not_settled_reason TEXT NOT NULL DEFAULT 'NOT_SETTLED_REASON_UNSPECIFIED'
    CHECK (not_settled_reason IN ('NOT_SETTLED_REASON_UNSPECIFIED', 'IN_CONTACT_RECEDING',
                                  'IN_CONTACT_COMPACTING', 'FRAGMENTS_APPROACHING',
                                  'PARTITION_CHANGING', 'WINDOW_INCOMPLETE')),
  end_time_cap_s REAL CHECK (end_time_cap_s >= 0),
  -- settled exactly when it stopped because it settled
  CHECK (settled = (stop_reason = 'STOP_SETTLED') OR stop_reason = 'STOP_REASON_UNSPECIFIED')
) STRICT;
CREATE TABLE fragments_v3 (
  job_id TEXT NOT NULL REFERENCES outcomes_v3(job_id),
  rank INTEGER NOT NULL CHECK (rank >= 0),
  mass_kg REAL NOT NULL CHECK (mass_kg > 0),
  particles INTEGER NOT NULL CHECK (particles >= 2),
  filling_factor_mean REAL CHECK (filling_factor_mean BETWEEN 0 AND 1),
  velocity_x_mps REAL,
  velocity_y_mps REAL,
  velocity_z_mps REAL,
  translational_energy_j REAL,
  rotational_energy_j REAL,
  vibrational_energy_j REAL,
  projectile_fraction REAL CHECK (projectile_fraction BETWEEN 0 AND 1),
  PRIMARY KEY (job_id, rank)
) STRICT, WITHOUT ROWID;
CREATE TABLE provenance_v3 (
  job_id TEXT PRIMARY KEY REFERENCES outcomes_v3(job_id),
  code_version TEXT NOT NULL,
  material_preset TEXT NOT NULL,
  material_json TEXT NOT NULL CHECK (json_valid(material_json)),
  numerics_json TEXT NOT NULL CHECK (json_valid(numerics_json)),
  choices_json TEXT NOT NULL CHECK (json_valid(choices_json)),
  canonical_spec TEXT NOT NULL CHECK (json_valid(canonical_spec)),
  created_at TEXT NOT NULL
) STRICT;
INSERT INTO outcomes_v3 SELECT *, 0, NULL, 'STOP_CAP_REACHED', 'NOT_SETTLED_REASON_UNSPECIFIED', NULL FROM outcomes;
INSERT INTO fragments_v3 SELECT * FROM fragments;
INSERT INTO provenance_v3 SELECT * FROM provenance;
DROP TABLE fragments;
DROP TABLE provenance;
DROP TABLE outcomes;
ALTER TABLE outcomes_v3 RENAME TO outcomes;
ALTER TABLE fragments_v3 RENAME TO fragments;
ALTER TABLE provenance_v3 RENAME TO provenance;
)sql";

// Version 4: the Slurm batch job of a job run by `fourpopd --executor slurm`
// (job/slurm_executor.hpp): its id, how often the job was submitted, and whether the batch job is
// still to be followed (queued or running in Slurm, or ended and not yet taken in). A daemon that
// starts again takes a followed batch job up again instead of submitting the job twice.
constexpr std::string_view kSlurmBatchesV4 = R"sql(
CREATE TABLE slurm_batches (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  slurm_job_id TEXT NOT NULL CHECK (length(slurm_job_id) > 0 AND slurm_job_id NOT GLOB '*[^0-9]*'),
  submissions INTEGER NOT NULL CHECK (submissions > 0),
  followed INTEGER NOT NULL CHECK (followed IN (0, 1)),
  submitted_at TEXT NOT NULL
) STRICT, WITHOUT ROWID;
CREATE INDEX slurm_batches_followed ON slurm_batches(followed, slurm_job_id);
)sql";

// The indexes of outcomes and fragments since version 3.
constexpr std::string_view kIndexesV3 = R"sql(
CREATE INDEX outcomes_largest_mass_kg ON outcomes(largest_mass_kg);
CREATE INDEX outcomes_second_mass_kg ON outcomes(second_mass_kg);
CREATE INDEX outcomes_power_law_mass_kg ON outcomes(power_law_mass_kg);
CREATE INDEX outcomes_sub_resolution_mass_kg ON outcomes(sub_resolution_mass_kg);
CREATE INDEX outcomes_kappa ON outcomes(kappa);
CREATE INDEX outcomes_class ON outcomes(broad_class, guttler_type);
CREATE INDEX fragments_mass ON fragments(mass_kg);
CREATE INDEX outcomes_settled ON outcomes(settled, stop_reason);
)sql";

std::string join(std::initializer_list<std::string_view> parts) {
  std::string sql;
  for (std::string_view part : parts) (sql += part) += '\n';
  return sql;
}

// The SQL that takes a database from `version` to `version + 1`.
std::string migration(int version) {
  switch (version) {
    case 0:  // the catalogue of collision jobs and their four-population outcomes
      return join({kSpecs, kJobs, kEvents, kOutcomesV1, kFragments,
                   "CREATE INDEX fragments_mass ON fragments(mass_kg);", kProvenance});
    case 1:
      return join({kSweeps, kSweepsBackfill});
    case 2:
      return join({kJobsSettling, kRebuildOutcomesV3, kIndexesV3});
    case 3:
      return join({kSlurmBatchesV4, add_outcome_columns_sql(4)});
    default:  // after the released migrations: outcome columns only
      return add_outcome_columns_sql(version + 1);
  }
}

}  // namespace

std::string current_schema_sql() {
  // What the migrations leave: jobs.progress_settling came with version 3, at the end of jobs.
  return join({kSpecs, kJobs, kEvents, create_outcomes_table_sql(), kFragments, kProvenance,
               kSweeps, kJobsSettling, kIndexesV3, kSlurmBatchesV4});
}

int schema_version(Connection& connection) {
  auto statement = connection.prepare("PRAGMA user_version");
  statement.step();
  return static_cast<int>(statement.column_int(0));
}

int migrate(Connection& connection, int target_version) {
  if (target_version < 0 || target_version > kSchemaVersion)
    throw std::invalid_argument("no schema version " + std::to_string(target_version));
  // One writer at a time migrates; a second daemon on the same file waits, then sees it done.
  WriteTransaction transaction(connection);
  const int found = schema_version(connection);
  if (found > kSchemaVersion)
    throw DatabaseError(SQLITE_ERROR, "catalogue schema version " + std::to_string(found) +
                                          " is newer than this fourpopd (" +
                                          std::to_string(kSchemaVersion) + "): upgrade fourpopd");
  if (found == 0 && target_version == kSchemaVersion) {
    connection.execute(current_schema_sql());
    connection.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  } else {
    for (int version = found; version < target_version; ++version) {
      connection.execute(migration(version));
      connection.execute("PRAGMA user_version = " + std::to_string(version + 1));
    }
  }
  transaction.commit();
  return found;
}

}  // namespace fourpop::catalogue
