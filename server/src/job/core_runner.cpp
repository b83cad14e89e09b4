#include "job/core_runner.hpp"

#include "fourpop/collision.hpp"

namespace fourpop::server {

CollisionRunner core_collision_runner() {
  return [](const CollisionSpec& spec, const ProgressCallback& progress, std::stop_token stop,
            const CheckpointOptions& checkpoints) {
    return run_collision(spec, progress, stop, checkpoints);
  };
}

}  // namespace fourpop::server
