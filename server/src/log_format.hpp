#pragma once
// The daemon's log line: "2026-12-21T23:50:02.123Z warn message", UTC, the level written as
// --log-level and docs/service.md name it (spdlog itself writes "warning" for warn).
#include <spdlog/formatter.h>

#include <memory>

namespace fourpop::server {

std::unique_ptr<spdlog::formatter> daemon_log_formatter();

}  // namespace fourpop::server
