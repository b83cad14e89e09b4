// End to end: a real fourpopd on a free loopback port with a temporary catalogue, driven only by
// the `fourpop` binary: submit --wait, status, show, list, query, export, cancel, watch, the
// not-found / usage / unauthenticated exit codes.
#include <fcntl.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"
#include "support/fixtures.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using fourpop::testing::DaemonProcess;
using fourpop::testing::lines_of;
using fourpop::testing::Process;
using fourpop::testing::run_in;
using fourpop::testing::slurp;
using fourpop::testing::TempDir;
using fourpop::testing::unused_port;

class ClientDaemon : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path daemon = FOURPOP_BIN_DIR "/fourpopd";
    ASSERT_TRUE(fs::exists(daemon)) << "fourpopd is not built in " FOURPOP_BIN_DIR;
    dir_ = std::make_unique<TempDir>();
    std::ofstream(dir_->file("token")) << "e2e-secret-token\n";
    address_ = "127.0.0.1:" + std::to_string(unused_port());
    // Ready when the health check answers (the daemon opens the catalogue first).
    const std::string failed =
        daemon_.start(daemon,
                      {"--listen", address_, "--db", "fourpop.db", "--workers", "1",
                       "--threads-per-job", "1", "--auth-token-file", "token"},
                      dir_->path(), dir_->path() / "fourpopd.log",
                      [this] { return fourpop("--timeout 2 health").code == 0; });
    ASSERT_TRUE(failed.empty()) << failed;
  }

  void TearDown() override {
    if (daemon_.running()) {
      EXPECT_TRUE(daemon_.stop()) << "fourpopd did not stop cleanly:\n" << daemon_.log();
    }
  }

  // `fourpop --server ADDR --token-file TOKEN ARGS`
  Process fourpop(const std::string& args, bool with_token = true, int limit_s = 120) {
    return run_in(dir_->path(), "timeout " + std::to_string(limit_s) +
                                    " " FOURPOP_BIN_DIR "/fourpop --server " + address_ +
                                    (with_token ? " --token-file token" : "") + " " + args);
  }

  std::unique_ptr<TempDir> dir_;
  std::string address_;
  DaemonProcess daemon_;
};

// About 500 particles for 2 ms of simulated time: seconds of compute.
const std::string kTiny =
    "--target-radius 0.03 --projectile-radius 0.015 --velocity 1 --spacing 0.005 --end-time 0.002";

TEST_F(ClientDaemon, SubmitWaitThenReadTheCatalogueBack) {
  const auto submitted = fourpop("submit --wait --format json " + kTiny);
  ASSERT_EQ(submitted.code, 0) << submitted.err;
  fourpop::v1::Outcome outcome;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(submitted.out, &outcome).ok())
      << submitted.out;
  const std::string job = outcome.job_id();
  ASSERT_FALSE(job.empty());
  EXPECT_EQ(outcome.spec().velocity_mps(), 1.0);
  EXPECT_GT(outcome.largest().mass_kg(), 0.0);
  EXPECT_NE(submitted.err.find("submitted job " + job), std::string::npos) << submitted.err;

  const auto status = fourpop("status " + job);
  EXPECT_EQ(status.code, 0);
  EXPECT_NE(status.out.find("SUCCEEDED"), std::string::npos) << status.out;

  const auto shown = fourpop("show " + job + " --format json");
  ASSERT_EQ(shown.code, 0) << shown.err;
  fourpop::v1::Outcome again;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(shown.out, &again).ok());
  EXPECT_EQ(again.largest().mass_kg(), outcome.largest().mass_kg());
  EXPECT_EQ(again.classification().broad(), outcome.classification().broad());
  const auto table = fourpop("show " + job);
  EXPECT_NE(table.out.find("sub_resolution"), std::string::npos);

  // The same spec again is the same run: the daemon returns the existing job.
  const auto duplicate = fourpop("submit --format json " + kTiny);
  EXPECT_EQ(duplicate.code, 0) << duplicate.err;
  EXPECT_NE(duplicate.err.find("already submitted: job " + job), std::string::npos)
      << duplicate.err;

  const auto listed = fourpop("list --format csv");
  ASSERT_EQ(listed.code, 0) << listed.err;
  const auto list_lines = lines_of(listed.out);
  ASSERT_EQ(list_lines.size(), 2u) << listed.out;
  EXPECT_EQ(list_lines[1].rfind(job + ",SUCCEEDED,", 0), 0u) << list_lines[1];
  EXPECT_EQ(fourpop("list --state running").out.find(job), std::string::npos);

  const auto hit = fourpop("query --filter velocity_mps=0.5:1.5 --format csv");
  ASSERT_EQ(hit.code, 0) << hit.err;
  ASSERT_EQ(lines_of(hit.out).size(), 2u) << hit.out;
  EXPECT_EQ(lines_of(hit.out)[1].rfind(job + ",", 0), 0u);
  const auto miss = fourpop("query --filter velocity_mps=5: --format csv");
  ASSERT_EQ(miss.code, 0) << miss.err;
  EXPECT_EQ(lines_of(miss.out).size(), 1u) << miss.out;  // header only
  const auto by_class =
      fourpop("query --class " + fourpop::v1::BroadClass_Name(outcome.classification().broad()));
  EXPECT_NE(by_class.out.find(job), std::string::npos) << by_class.out << by_class.err;
  EXPECT_EQ(fourpop("query --filter no_such_column=1:2").code, 2);

  const fs::path csv = dir_->path() / "export.csv";
  const auto exported = fourpop("export --output " + csv.string());
  ASSERT_EQ(exported.code, 0) << exported.err;
  const auto csv_lines = lines_of(slurp(csv));
  ASSERT_EQ(csv_lines.size(), 2u);
  EXPECT_EQ(csv_lines[0].rfind("job_id,target_radius_m,", 0), 0u);
  const auto jsonl = fourpop("export --format jsonl");
  ASSERT_EQ(jsonl.code, 0) << jsonl.err;
  ASSERT_EQ(lines_of(jsonl.out).size(), 1u);
  fourpop::v1::Outcome exported_outcome;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(lines_of(jsonl.out)[0], &exported_outcome).ok());
  EXPECT_EQ(exported_outcome.job_id(), job);
  // The coagulation table: the job's row when it settled, none (and the count said) when not;
  // only export writes it.
  const auto coag = fourpop("export --format coag");
  ASSERT_EQ(coag.code, 0) << coag.err;
  const auto coag_lines = lines_of(coag.out);
  EXPECT_EQ(coag_lines[0].rfind("catalogue_id,code_version,target_mass_kg,", 0), 0u);
  if (exported_outcome.settled()) {
    ASSERT_EQ(coag_lines.size(), 2u) << coag.out;
    EXPECT_EQ(coag_lines[1].rfind(job + ",", 0), 0u) << coag_lines[1];
  } else {
    EXPECT_EQ(coag_lines.size(), 1u) << coag.out;
    EXPECT_NE(coag.err.find("1 unsettled left out"), std::string::npos) << coag.err;
  }
  // predict: the daemon and an exported JSONL answer alike. This run ended at its 2 ms cap, not
  // settled, so nothing answers for its spec (exit 3, the reason said); a reach outside [0, 1]
  // is refused naming the field (exit 2). Exact answers and interpolation: api_predict_test.
  ASSERT_FALSE(exported_outcome.settled());
  const fs::path records = dir_->path() / "export.jsonl";
  ASSERT_EQ(fourpop("export --format jsonl --output " + records.string()).code, 0);
  for (const std::string& from : {std::string(), " --from " + records.string()}) {
    const auto predicted = fourpop("predict " + kTiny + from);
    EXPECT_EQ(predicted.code, 3) << predicted.out << predicted.err;
    EXPECT_NE(predicted.err.find("no prediction: no settled outcome"), std::string::npos)
        << predicted.err;
    const auto bad_reach = fourpop("predict --reach 5 " + kTiny + from);
    EXPECT_EQ(bad_reach.code, 2) << bad_reach.err;
    EXPECT_NE(bad_reach.err.find("max_log_velocity_distance"), std::string::npos) << bad_reach.err;
  }
  const auto coag_elsewhere = fourpop("query --format coag");
  EXPECT_EQ(coag_elsewhere.code, 2);
  EXPECT_NE(coag_elsewhere.err.find("only by `fourpop export`"), std::string::npos)
      << coag_elsewhere.err;

  EXPECT_EQ(fourpop("show no-such-job").code, 3);
  EXPECT_EQ(fourpop("status no-such-job").code, 3);
}

// fourpop report --sweep: the figures of a sweep's succeeded jobs, fetched from the daemon, with
// the CSV behind them holding one row per job (the drawing itself: client_report_test).
TEST_F(ClientDaemon, AReportOfASweepDrawsItsFigures) {
  const auto swept = fourpop("sweep --format json " + kTiny + " --velocities 1,2");
  ASSERT_EQ(swept.code, 0) << swept.err;
  const auto at = swept.out.find("\"sweep_id\": \"");
  ASSERT_NE(at, std::string::npos) << swept.out;
  const std::string sweep = swept.out.substr(at + 13, swept.out.find('"', at + 13) - at - 13);
  ASSERT_TRUE(fourpop::testing::eventually(
      [&] { return lines_of(fourpop("list --state succeeded --format csv").out).size() == 3; },
      std::chrono::seconds(60)));
  const fs::path figures = dir_->path() / "figures";
  const auto report = fourpop("report --sweep " + sweep + " --output-dir " + figures.string());
  ASSERT_EQ(report.code, 0) << report.err;
  EXPECT_NE(report.err.find("report of 2 outcomes"), std::string::npos) << report.err;
  EXPECT_TRUE(fs::exists(figures / "populations.png"));
  EXPECT_EQ(lines_of(slurp(figures / "populations.csv")).size(), 3u);  // header + 2 jobs
  // The same outcomes by a catalogue query instead of the sweep id.
  const fs::path queried = dir_->path() / "queried";
  const auto by_query =
      fourpop("report --filter velocity_mps=1:2 --output-dir " + queried.string());
  ASSERT_EQ(by_query.code, 0) << by_query.err;
  EXPECT_EQ(lines_of(slurp(queried / "populations.csv")).size(), 3u);
  const auto unknown = fourpop("report --sweep no-such-sweep --output-dir " + figures.string());
  EXPECT_EQ(unknown.code, 3) << unknown.err;
  EXPECT_NE(unknown.err.find("no succeeded job"), std::string::npos) << unknown.err;
}

TEST_F(ClientDaemon, CancelAQueuedOrRunningJob) {
  // Long enough (5 s simulated) that it is still queued or running when cancelled.
  const auto submitted = fourpop(
      "submit --format json --target-radius 0.03 --projectile-radius "
      "0.015 --velocity 1 --spacing 0.005 --end-time 5");
  ASSERT_EQ(submitted.code, 0) << submitted.err;
  const auto start = submitted.out.find("\"id\": \"");
  ASSERT_NE(start, std::string::npos) << submitted.out;
  const std::string job =
      submitted.out.substr(start + 7, submitted.out.find('"', start + 7) - start - 7);
  const auto cancelled = fourpop("cancel " + job);
  ASSERT_EQ(cancelled.code, 0) << cancelled.err;
  const auto watched = fourpop("watch " + job);
  EXPECT_EQ(watched.code, 6) << watched.out << watched.err;  // CANCELLED
  EXPECT_NE(watched.out.find("CANCELLED"), std::string::npos) << watched.out;
  EXPECT_NE(fourpop("status " + job).out.find("CANCELLED"), std::string::npos);
}

// `export -o PATH` wrote PATH.partial and renamed it over whatever PATH was: a symbolic link
// became a regular file, a FIFO (or, as root, a device node) was replaced, `-o -` made a file
// named "-", a failed rename left PATH.partial. Now a regular file is replaced through a
// temporary beside it (keeping its permissions), a FIFO is written as it is, '-' is standard
// output, a link or a directory is refused naming --output (exit 2), and nothing is left behind.
TEST_F(ClientDaemon, ExportReplacesOnlyRegularFilesAndNeverLeavesItsTemporary) {
  const fs::path work = dir_->path() / "exports";
  fs::create_directory(work);
  const auto names = [&work] {
    std::set<std::string> found;
    for (const auto& entry : fs::directory_iterator(work))
      found.insert(entry.path().filename().string());
    return found;
  };

  const auto to_stdout = fourpop("export -o -");
  ASSERT_EQ(to_stdout.code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out.rfind("job_id,", 0), 0u) << to_stdout.out;
  EXPECT_FALSE(fs::exists(dir_->path() / "-"));

  const fs::path file = work / "old.csv";
  std::ofstream(file) << "old contents\n";
  const auto mode = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read;
  fs::permissions(file, mode);
  const auto replaced = fourpop("export -o " + file.string());
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  EXPECT_EQ(slurp(file).rfind("job_id,", 0), 0u);
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all, mode);

  const fs::path link = work / "link.csv";
  fs::create_symlink(file, link);
  std::ofstream(file) << "kept\n";
  const auto linked = fourpop("export -o " + link.string());
  EXPECT_EQ(linked.code, 2) << linked.err;
  EXPECT_NE(linked.err.find("--output: '" + link.string() + "' is a symbolic link"),
            std::string::npos)
      << linked.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(file), "kept\n");

  const fs::path directory = work / "dir";
  fs::create_directory(directory);
  const auto into_directory = fourpop("export -o " + directory.string());
  EXPECT_EQ(into_directory.code, 2) << into_directory.err;
  EXPECT_NE(into_directory.err.find("is a directory"), std::string::npos) << into_directory.err;

  const fs::path fifo = work / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Holding the FIFO open for reading lets the export's open for writing return at once.
  const int reader = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const auto piped = fourpop("export -o " + fifo.string());
  EXPECT_EQ(piped.code, 0) << piped.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  char buffer[8192];
  const ssize_t got = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  ASSERT_GT(got, 0);
  EXPECT_EQ(std::string(buffer, static_cast<std::size_t>(got)).rfind("job_id,", 0), 0u);

  // A failure after the temporary was made (no server to answer) removes it.
  ASSERT_TRUE(daemon_.stop());
  const auto unreachable = fourpop("--timeout 2 export -o " + (work / "new.csv").string());
  EXPECT_EQ(unreachable.code, 5) << unreachable.err;
  EXPECT_EQ(names(), (std::set<std::string>{"dir", "link.csv", "old.csv", "pipe"}));
}

TEST_F(ClientDaemon, RefusalsMapToExitCodes) {
  const auto no_token = fourpop("list", /*with_token=*/false);
  EXPECT_EQ(no_token.code, 4) << no_token.err;
  // The log names the level as --log-level does ("warn"), not spdlog's "warning".
  EXPECT_TRUE(fourpop::testing::eventually([&] {
    return daemon_.log().find("Z warn authentication refused") != std::string::npos;
  })) << daemon_.log();
  EXPECT_EQ(daemon_.log().find(" warning "), std::string::npos) << daemon_.log();
  const auto wrong = fourpop("--token wrong list", /*with_token=*/false);
  EXPECT_EQ(wrong.code, 4) << wrong.err;
  const auto invalid = fourpop("submit " + kTiny + " --target-phi 0.9");
  EXPECT_EQ(invalid.code, 2) << invalid.err;
  EXPECT_NE(invalid.err.find("target.filling_factor"), std::string::npos) << invalid.err;
  std::string filters;
  for (int i = 0; i < 1000; ++i) filters += " --filter velocity_mps=0:";
  const auto too_many = fourpop("query" + filters);
  EXPECT_EQ(too_many.code, 2) << too_many.err;
  EXPECT_NE(too_many.err.find("at most 64"), std::string::npos) << too_many.err;
}

// gRPC aborts the client (exit 134) on a metadata value outside printable ASCII and prints the
// value, token and all; a token above gRPC's 8 KiB metadata limit fails the call as if the server
// were at fault. Both are usage errors (exit 2) whose message says what is wrong, never the token.
TEST_F(ClientDaemon, ATokenGrpcCannotCarryIsAUsageErrorThatNeverShowsTheToken) {
  const std::string secret = "e2e-secret-token";  // the daemon's token (SetUp)
  std::ofstream(dir_->file("bom-token"), std::ios::binary) << "\xEF\xBB\xBF" << secret << "\n";
  std::ofstream(dir_->file("tab-token"), std::ios::binary) << secret << "\tx\n";
  std::ofstream(dir_->file("nul-token"), std::ios::binary) << secret << '\0' << "x\n";
  std::ofstream(dir_->file("long-token"), std::ios::binary) << secret << std::string(9000, 'a');
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--token-file bom-token list", "UTF-8 byte-order mark"},
      {"--token-file tab-token list", "a tab at byte 17"},
      {"--token-file nul-token list", "a NUL byte at byte 17"},
      {"--token-file long-token list", "at most 4096 bytes"},
      {"--token \"$(printf 'e2e-secret-token\\001')\" list", "a control byte"},
      {"--token \"$(printf 'e2e-secret-t\\303\\251ken')\" status job-x", "a non-ASCII byte"},
  };
  for (const auto& [args, says] : cases) {
    const auto result = fourpop(args, /*with_token=*/false);
    EXPECT_EQ(result.code, 2) << args << '\n' << result.err;
    EXPECT_NE(result.err.find(says), std::string::npos) << args << '\n' << result.err;
    EXPECT_EQ(result.err.find("secret"), std::string::npos) << args << '\n' << result.err;
    EXPECT_EQ(result.out.find("secret"), std::string::npos) << args << '\n' << result.out;
  }
  // $FOURPOP_TOKEN goes through the same check.
  const auto env = run_in(
      dir_->path(), "FOURPOP_TOKEN=\"$(printf 'e2e-secret\\ttoken')\" timeout 60 " +
                        std::string(FOURPOP_BIN_DIR) + "/fourpop --server " + address_ + " list");
  EXPECT_EQ(env.code, 2) << env.err;
  EXPECT_EQ(env.err.find("secret"), std::string::npos) << env.err;
  // Up to the limit a token reaches the daemon, which refuses this one as wrong (exit 4): the
  // limit leaves room for the call's other headers.
  std::ofstream(dir_->file("max-token"), std::ios::binary) << std::string(4096, 'a') << "\n";
  const auto longest = fourpop("--token-file max-token list", /*with_token=*/false);
  EXPECT_EQ(longest.code, 4) << longest.err;
}

}  // namespace
