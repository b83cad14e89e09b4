// fourpop run: one collision on this machine, no server (batch mode for a laptop or a cluster
// job). Same core as the daemon's workers: validate, simulate, analyse, print the outcome.
#include <chrono>
#include <memory>
#include <mutex>
#include <stop_token>

#include "commands/commands.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/collision.hpp"
#include "fourpop/error.hpp"
#include "job_format.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "spec_flags.hpp"

namespace fourpop::client {
namespace {

using Clock = std::chrono::steady_clock;

// A terminal gets a redrawn bar (at most 10 times a second); a log gets a line every 10 s.
class RunProgress {
 public:
  RunProgress(std::ostream& err, bool live) : err_(err), live_(live) {}

  void operator()(const SimulationProgress& p) {
    const auto now = Clock::now();
    std::lock_guard lock(mutex_);
    if (now - last_ < (live_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(10'000)))
      return;
    last_ = now;
    const v1::Progress progress = api::to_proto(p);
    if (live_) {
      err_ << '\r' << progress_bar(progress) << "\x1b[K" << std::flush;
      shown_ = true;
    } else {
      err_ << "fourpop: run " << progress_bar(progress, 20) << '\n' << std::flush;
    }
  }

  void finish() {
    std::lock_guard lock(mutex_);
    if (shown_) err_ << '\n' << std::flush;
    shown_ = false;
  }

 private:
  std::ostream& err_;
  bool live_;
  std::mutex mutex_;
  Clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace

Command add_run_command(CLI::App& parent, Context& context) {
  struct Options {
    SpecFlags spec;
    std::optional<std::string> snapshot_directory;
    std::optional<std::uint32_t> snapshot_count;
    std::optional<std::uint32_t> threads;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "run",
      "Run one collision locally, without a server, and print its outcome record "
      "(progress bar on a terminal; Ctrl-C cancels, exit 6)");
  add_spec_flags(*command, options->spec);
  command->add_option("--snapshots", options->snapshot_directory,
                      "write HDF5 + XDMF snapshots of the particle state into this directory");
  command
      ->add_option("--snapshot-count", options->snapshot_count,
                   "snapshots evenly spaced in simulated time (with --snapshots; default 10)")
      ->transform(decimal_integer());
  command->add_option("--threads", options->threads, "worker threads (0 = all cores)")
      ->transform(decimal_integer());

  return {
      command, [options, &context]() -> int {
        v1::CollisionSpec message = build_spec(options->spec);
        if (options->snapshot_directory) {
          message.mutable_snapshots()->set_directory(*options->snapshot_directory);
          if (!options->snapshot_count && message.snapshots().count() == 0)
            message.mutable_snapshots()->set_count(10);
        }
        if (options->snapshot_count)
          message.mutable_snapshots()->set_count(*options->snapshot_count);
        if (options->threads) message.mutable_numerics()->set_threads(*options->threads);
        const CollisionSpec spec = api::from_proto(message);
        validate_spec(spec);  // refuses before anything is allocated (SpecError -> exit 2)

        std::stop_source stop;
        auto& err = context.streams.err;
        InterruptScope interrupt(context.interrupts, [stop]() mutable { stop.request_stop(); });
        RunProgress progress(err, context.streams.err_is_tty);
        Outcome outcome;
        try {
          outcome = run_collision(
              spec, [&progress](const SimulationProgress& p) { progress(p); }, stop.get_token());
        } catch (const Cancelled&) {
          progress.finish();
          throw CommandError(ExitCode::cancelled, "run cancelled");
        } catch (const SimulationError& e) {
          progress.finish();
          throw CommandError(ExitCode::failure, std::string("the simulation failed: ") + e.what());
        } catch (...) {
          progress.finish();
          throw;
        }
        progress.finish();
        print_outcome(context.streams.out, api::to_proto(outcome), context.format());
        return 0;
      }};
}

}  // namespace fourpop::client
