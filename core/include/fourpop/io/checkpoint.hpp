#pragma once
// Checkpoint files: a run's whole state between two accepted steps, so that a run killed or
// stopped can go on from there (docs/deploy.md, "Checkpoints"; simulate() in
// fourpop/simulation.hpp writes and resumes them). The file, all integers and doubles as the
// machine holds them (little-endian):
//   magic "4POPCKPT" (8 bytes), byte-order probe u32 0x01020304, format version u32,
//   file size u64, code version (u64 length + bytes), spec identity (u64 length + bytes: one
//   "name=value" line per spec field, checkpoint_spec_identity), particles u64, step u64,
//   simulated time f64, payload (u64 length + bytes: the sections of the run's state,
//   fourpop/io/state_stream.hpp), FNV-1a 64 of every byte before it (u64).
// A file is refused (CheckpointError, with the reason) when it is not a checkpoint, of another
// byte order or format version, shorter or longer than it says, fails its checksum, or was written
// by another code version or for another spec.
#include <cstdint>
#include <string>
#include <string_view>

#include "fourpop/io/state_stream.hpp"
#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

// What a checkpoint says of itself, outside its payload.
struct CheckpointInfo {
  std::string code_version;
  std::string spec_identity;
  std::uint64_t particles = 0;  // in the run at the checkpoint (removed ones not counted)
  std::uint64_t step = 0;       // accepted steps done
  double time_s = 0;            // simulated time reached, s
  std::uint64_t bytes = 0;      // the file's size
};

struct Checkpoint {
  CheckpointInfo info;
  std::string file;  // the whole file as read (the payload is not copied out of it)
  std::size_t payload_at = 0, payload_size = 0;
  std::string_view payload() const noexcept {
    return std::string_view(file).substr(payload_at, payload_size);
  }
};

// The spec as the checkpoint is keyed by: every field of CollisionSpec, one "path=value" line
// each (doubles with 17 digits, so two specs that differ in any bit differ here).
std::string checkpoint_spec_identity(const CollisionSpec& spec);

// "<path>.tmp": where a checkpoint is written before it is renamed over `path`.
std::string checkpoint_temporary_path(const std::string& path);

// Writes the checkpoint to <path>.tmp, fsyncs it, renames it over `path` and fsyncs the
// directory: `path` holds either the previous checkpoint or this one, never part of one.
// Returns the bytes written; throws CheckpointError naming the path and the system's reason.
std::uint64_t write_checkpoint(const std::string& path, const CheckpointInfo& info,
                               std::string_view payload);

// Reads and checks the checkpoint at `path` against this code and `spec_identity`; throws
// CheckpointError saying why it is refused.
Checkpoint read_checkpoint(const std::string& path, const std::string& spec_identity);

// FNV-1a 64 (Fowler, Noll, Vo) of `bytes`: the file's checksum, and the run's check that a
// resumed set-up made the same initial state. `hash`: the value after the bytes before (FNV-1a
// goes byte by byte, so a file is hashed in pieces).
inline constexpr std::uint64_t kFnv1a64Basis = 14695981039346656037ULL;
std::uint64_t checkpoint_checksum(std::string_view bytes,
                                  std::uint64_t hash = kFnv1a64Basis) noexcept;

// True when `path` exists (a checkpoint to try, or to refuse).
bool checkpoint_exists(const std::string& path);

// Removes `path` and <path>.tmp if they exist (after the run's outcome is safe); never throws.
void remove_checkpoint(const std::string& path) noexcept;

}  // namespace fourpop
