#include "job_watch.hpp"

#include <chrono>

#include "job_format.hpp"
#include "outcome_format.hpp"

namespace fourpop::client {
namespace {

using Clock = std::chrono::steady_clock;

// Plain lines go to logs: one per state change, otherwise at most one a second.
constexpr auto kPlainLineInterval = std::chrono::seconds(1);

class ProgressPrinter {
 public:
  explicit ProgressPrinter(const WatchDisplay& display) : display_(display) {}

  void update(const v1::Job& job) {
    if (display_.json_lines) {
      display_.stream << json_text(job, false) << '\n' << std::flush;
      return;
    }
    const auto now = Clock::now();
    const bool state_changed = !printed_ || job.state() != last_state_;
    if (display_.live) {
      if (job.state() == v1::RUNNING) {
        display_.stream << '\r' << progress_bar(job.progress()) << "\x1b[K" << std::flush;
        bar_shown_ = true;
      } else if (state_changed) {
        if (bar_shown_) display_.stream << '\n';
        display_.stream << progress_line(job) << '\n' << std::flush;
        bar_shown_ = false;
      }
    } else if (state_changed || now - last_line_ >= kPlainLineInterval) {
      display_.stream << progress_line(job) << '\n' << std::flush;
      last_line_ = now;
    }
    printed_ = true;
    last_state_ = job.state();
  }

  // Ends a live bar so the next message starts on its own line.
  void finish() {
    if (display_.live && bar_shown_) display_.stream << '\n' << std::flush;
    bar_shown_ = false;
  }

 private:
  const WatchDisplay& display_;
  bool printed_ = false;
  bool bar_shown_ = false;
  v1::JobState last_state_ = v1::JOB_STATE_UNSPECIFIED;
  Clock::time_point last_line_{};
};

}  // namespace

v1::Job follow_job(Connection& connection, const Context& context, const std::string& job_id,
                   const WatchDisplay& display) {
  auto call = connection.context(/*with_deadline=*/false);
  grpc::ClientContext* call_context = call.get();
  InterruptScope interrupt(context.interrupts, [call_context] { call_context->TryCancel(); });

  v1::WatchJobRequest request;
  request.set_job_id(job_id);
  auto reader = connection.stub().WatchJob(call_context, request);
  ProgressPrinter printer(display);
  v1::Job job;
  bool received = false;
  while (reader->Read(&job)) {
    received = true;
    printer.update(job);
  }
  const grpc::Status status = reader->Finish();
  printer.finish();

  if (context.interrupts && context.interrupts->interrupted())
    throw CommandError(ExitCode::cancelled, "stopped watching; job " + job_id +
                                                " keeps running on the server (" +
                                                "`fourpop cancel " + job_id + "` cancels it)");
  if (received && is_finished(job.state())) return job;
  if (!status.ok()) {
    if (received && (status.error_code() == grpc::StatusCode::UNAVAILABLE ||
                     status.error_code() == grpc::StatusCode::CANCELLED))
      throw CommandError(ExitCode::unavailable,
                         "lost connection to fourpopd at " + connection.server() +
                             " while watching job " + job_id + ": " + status.error_message() +
                             " (the job stays in the catalogue; `fourpop watch " + job_id +
                             "` resumes once the daemon is back)");
    connection.check(status, "watching job " + job_id);
  }
  // The stream ended before the job did (the daemon is shutting down): report the last state.
  auto get_context = connection.context();
  v1::GetJobRequest get;
  get.set_job_id(job_id);
  v1::Job latest;
  connection.check(connection.stub().GetJob(get_context.get(), get, &latest),
                   "reading job " + job_id);
  if (!is_finished(latest.state()))
    throw CommandError(ExitCode::unavailable,
                       "fourpopd at " + connection.server() + " ended the watch of job " + job_id +
                           " while it was " + v1::JobState_Name(latest.state()) +
                           " (the daemon may be shutting down)");
  printer.update(latest);
  printer.finish();
  return latest;
}

void require_success(const v1::Job& job) {
  switch (job.state()) {
    case v1::SUCCEEDED:
      return;
    case v1::CANCELLED:
      throw CommandError(ExitCode::cancelled, "job " + job.id() + " was cancelled");
    case v1::FAILED:
      throw CommandError(ExitCode::failure, "job " + job.id() + " failed: " + job.error());
    default:
      throw CommandError(ExitCode::failure,
                         "job " + job.id() + " is " + v1::JobState_Name(job.state()));
  }
}

}  // namespace fourpop::client
