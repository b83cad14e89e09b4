#pragma once
// The production runner of the worker pool: the core's run_collision. Kept in its own translation
// unit so tests that inject a stand-in runner do not link the whole simulation.
#include "job/job_service.hpp"

namespace fourpop::server {

CollisionRunner core_collision_runner();

}  // namespace fourpop::server
