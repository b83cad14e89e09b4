// fourpop run: one collision on this machine, no server (batch mode for a laptop or a cluster
// job). Same core as the daemon's workers: validate, simulate, analyse, print the outcome. With
// --checkpoint it resumes from and writes checkpoints (docs/deploy.md, "Checkpoints"), and
// SIGTERM/SIGINT write one and exit 7 instead of cancelling. With --progress-file it keeps the
// run's progress in a file, for a daemon that follows the run from outside (fourpopd --executor
// slurm, server/src/job/slurm_executor.cpp).
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>

#include "commands/commands.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/collision.hpp"
#include "fourpop/error.hpp"
#include "fourpop/io/checkpoint.hpp"
#include "fourpop/number_text.hpp"
#include "job_format.hpp"
#include "numbers.hpp"
#include "outcome_format.hpp"
#include "spec_flags.hpp"

namespace fourpop::client {
namespace {

using Clock = std::chrono::steady_clock;
using RunProgressNote = std::function<void(const std::string&)>;

// --checkpoint FILE and --progress-file FILE must name a file in a directory that exists.
void check_file_path(const std::string& flag, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw CommandError(ExitCode::usage, flag + ": the file name is empty");
  std::error_code ignored;
  if (fs::is_directory(path, ignored))
    throw CommandError(ExitCode::usage, flag + ": '" + shorten_for_message(path) +
                                            "' is a directory; name a file in it");
  const fs::path directory = fs::path(path).parent_path();
  if (!directory.empty() && !fs::is_directory(directory, ignored))
    throw CommandError(
        ExitCode::usage,
        flag + ": directory '" + shorten_for_message(directory.string()) + "' does not exist");
}

// --progress-file FILE: the newest progress as the protobuf JSON of fourpop.v1.Progress (the same
// mapping the daemon's watch shows, api::to_proto), at most once a second and at the end,
// through FILE.part and a rename so a reader never sees half of it. A write that fails is said
// once and the run goes on.
class ProgressFile {
 public:
  ProgressFile(std::string path, RunProgressNote note) : path_(std::move(path)), note_(note) {}

  void operator()(const SimulationProgress& p, bool last = false) {
    const auto now = Clock::now();
    std::lock_guard lock(mutex_);
    if (!last && now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const std::string part = path_ + ".part";
    {
      std::ofstream out(part, std::ios::trunc);
      out << api::to_json(api::to_proto(p), false) << '\n';
      out.close();
      std::error_code error;
      if (out) std::filesystem::rename(part, path_, error);
      if ((!out || error) && !failed_) {
        failed_ = true;
        note_("--progress-file: cannot write " + path_ + (error ? ": " + error.message() : ""));
      }
    }
  }

 private:
  std::string path_;
  RunProgressNote note_;
  std::mutex mutex_;
  Clock::time_point last_{};
  bool failed_ = false;
};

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

  // A line of its own ("fourpop: <text>"), over a live bar, which the next report redraws.
  void note(const std::string& text) {
    std::lock_guard lock(mutex_);
    if (shown_) err_ << "\r\x1b[K";
    err_ << "fourpop: " << text << '\n' << std::flush;
    if (live_) last_ = {};  // redraw the bar at once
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
    std::optional<std::string> checkpoint;
    double checkpoint_interval_s = 600;
    std::optional<std::string> progress_file;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = parent.add_subcommand(
      "run",
      "Run one collision locally, without a server, and print its outcome record "
      "(progress bar on a terminal; Ctrl-C cancels, exit 6; with --checkpoint, SIGTERM/SIGINT "
      "write the checkpoint and exit 7)");
  add_spec_flags(*command, options->spec);
  command->add_option("--snapshots", options->snapshot_directory,
                      "write HDF5 + XDMF snapshots of the particle state into this directory");
  command
      ->add_option("--snapshot-count", options->snapshot_count,
                   "snapshots evenly spaced in simulated time (with --snapshots; default 10)")
      ->transform(decimal_integer());
  command->add_option("--threads", options->threads, "worker threads (0 = all cores)")
      ->transform(decimal_integer());
  CLI::Option* checkpoint = command
                                ->add_option("--checkpoint", options->checkpoint,
                                             "resume from FILE when it holds a checkpoint of this "
                                             "spec and code, write one there every "
                                             "--checkpoint-interval and on SIGTERM/SIGINT (then "
                                             "exit 7); removed once the outcome is "
                                             "printed")
                                ->type_name("FILE");
  command
      ->add_option("--checkpoint-interval", options->checkpoint_interval_s,
                   "wall time between checkpoints, s, in [1, 604800] (with --checkpoint)")
      ->default_val(600.0)
      ->check(decimal_number())
      ->check(checkpoint_interval_seconds())
      ->needs(checkpoint);
  command
      ->add_option("--progress-file", options->progress_file,
                   "keep the run's progress in FILE (JSON of fourpop.v1.Progress, rewritten "
                   "atomically at most once a second and at the end)")
      ->type_name("FILE");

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
        if (options->checkpoint) check_file_path("--checkpoint", *options->checkpoint);
        if (options->progress_file) check_file_path("--progress-file", *options->progress_file);

        std::stop_source stop;
        std::atomic<bool> save_and_stop{false};
        auto& err = context.streams.err;
        // With a checkpoint file an interrupt writes it and stops (exit 7); without, it cancels.
        InterruptScope interrupt(
            context.interrupts, [stop, &save_and_stop, with = bool(options->checkpoint)]() mutable {
              if (with)
                save_and_stop = true;
              else
                stop.request_stop();
            });
        RunProgress progress(err, context.streams.err_is_tty);
        std::optional<ProgressFile> progress_file;
        if (options->progress_file)
          progress_file.emplace(*options->progress_file,
                                [&progress](const std::string& text) { progress.note(text); });
        std::optional<SimulationProgress> latest;
        const auto report = [&](const SimulationProgress& p) {
          progress(p);
          if (progress_file) {
            latest = p;
            (*progress_file)(p);
          }
        };
        CheckpointOptions checkpoints;
        if (options->checkpoint) {
          checkpoints.path = *options->checkpoint;
          checkpoints.interval_s = options->checkpoint_interval_s;
          checkpoints.stop_requested = &save_and_stop;
          checkpoints.on_event = [&progress](const CheckpointEvent& e) {
            progress.note(e.message);
          };
        }
        Outcome outcome;
        try {
          outcome = run_collision(spec, report, stop.get_token(), checkpoints);
        } catch (const Checkpointed& c) {
          progress.finish();
          throw CommandError(ExitCode::checkpointed,
                             "run interrupted at step " + std::to_string(c.step()) +
                                 ", t = " + number_text(c.time_s(), 6) + " s; its checkpoint is " +
                                 c.path() + ": the same command resumes it (exit 7)");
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
        if (progress_file && latest) (*progress_file)(*latest, true);
        print_outcome(context.streams.out, api::to_proto(outcome), context.format());
        context.streams.out.flush();
        if (options->checkpoint) remove_checkpoint(*options->checkpoint);  // the outcome is out
        return 0;
      }};
}

}  // namespace fourpop::client
