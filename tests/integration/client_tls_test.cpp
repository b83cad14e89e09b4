// End to end over TLS: a throw-away CA signs a certificate for 127.0.0.1 and localhost,
// build/bin/fourpopd serves it with a bearer token, and the `fourpop` binary submits a tiny job,
// waits for it and reads it back from the catalogue when it trusts that CA. A client on the
// system roots, one trusting another CA and a plaintext one are refused with exit code 5 before
// anything reaches the daemon. The commands are the worked example of docs/deploy.md, "## TLS",
// run in a temporary directory on a free port, so the documented example is the tested one.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "fourpop/v1/collision.pb.h"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using fourpop::testing::contains;
using fourpop::testing::DaemonProcess;
using fourpop::testing::lines_of;
using fourpop::testing::Process;
using fourpop::testing::run_in;
using fourpop::testing::slurp;
using fourpop::testing::TempDir;
using fourpop::testing::unused_port;

// docs/deploy.md "## TLS", worked example, verbatim: the CA, the server's key and certificate
// (subjectAltName IP:127.0.0.1 and DNS:localhost, since the client checks the name it dialled)
// and the token. P-256 keys keep the set-up at a few milliseconds.
const std::vector<std::string> kMakeCredentials = {
    "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 365 "
    "-subj \"/CN=fourpop test CA\" -keyout ca.key -out ca.crt",
    "openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes "
    "-subj \"/CN=localhost\" -keyout server.key -out server.csr",
    "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > server.ext",
    "openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 365 "
    "-extfile server.ext -out server.crt",
    "(umask 077; head -c 32 /dev/urandom | base64 > token)",
};

// A second, unrelated CA: what a client trusts when it was handed the wrong ca.crt.
const std::string kMakeOtherCa =
    "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 365 "
    "-subj \"/CN=some other CA\" -keyout other-ca.key -out other-ca.crt";

// The smallest collision the other client tests run: about 500 particles, 2 ms simulated.
const std::string kTiny =
    "--target-radius 0.03 --projectile-radius 0.015 --velocity 1 --spacing 0.005 --end-time 0.002";

class ClientTls : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path daemon = FOURPOP_BIN_DIR "/fourpopd";
    ASSERT_TRUE(fs::exists(daemon)) << "fourpopd is not built in " FOURPOP_BIN_DIR;
    temp_ = std::make_unique<TempDir>();
    dir_ = temp_->path();
    // openssl is a test dependency (scripts/setup-deps.sh installs it): a missing tool fails.
    for (const auto& step : kMakeCredentials) ASSERT_EQ(shell(step), 0) << step << ":\n" << log();
    ASSERT_EQ(shell(kMakeOtherCa), 0) << kMakeOtherCa << ":\n" << log();

    port_ = std::to_string(unused_port());
    address_ = "127.0.0.1:" + port_;
    // Relative paths, as in docs/deploy.md: the daemon runs in the credentials' directory. Ready
    // when a trusting client's health check answers.
    const std::string failed = daemon_.start(
        daemon,
        {"--listen", address_, "--db", "fourpop.db", "--workers", "1", "--threads-per-job", "1",
         "--auth-token-file", "token", "--tls-cert", "server.crt", "--tls-key", "server.key"},
        dir_, dir_ / "fourpopd.log", [this] { return trusting("--timeout 2 health").code == 0; },
        std::chrono::seconds(20));
    ASSERT_TRUE(failed.empty()) << failed;
  }

  void TearDown() override {
    if (daemon_.running()) {
      EXPECT_TRUE(daemon_.stop()) << "fourpopd did not stop cleanly:\n" << daemon_.log();
    }
  }

  // `cd DIR && (COMMAND)`, its output appended to DIR/setup.log; the exit code. The subshell
  // keeps a redirection inside COMMAND (`> server.ext`) from being overridden by the log's.
  int shell(const std::string& command) {
    const std::string line = "cd '" + dir_.string() + "' && (" + command + ") >>setup.log 2>&1";
    const int status = std::system(line.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const { return slurp(dir_ / "setup.log"); }

  // `fourpop ARGS` run in DIR (so ca.crt, token are the files made there), stdin closed and
  // bounded in time: a client that hung on a handshake would fail the test, not stall it.
  // GRPC_DEFAULT_SSL_ROOTS_FILE_PATH replaces gRPC's default roots; unset, "no --ca-cert"
  // means the roots gRPC finds on the machine, whatever the caller's environment says.
  Process fourpop(const std::string& args) {
    return run_in(dir_, "env -u GRPC_DEFAULT_SSL_ROOTS_FILE_PATH timeout 60 " FOURPOP_BIN_DIR
                        "/fourpop " +
                            args);
  }
  // The documented client: TLS, trusting the test CA, with the token.
  Process trusting(const std::string& args) {
    return fourpop("--tls --ca-cert ca.crt --server " + address_ + " --token-file token " + args);
  }

  // A refused client: exit code 5 (docs/cli.md, "server unavailable"), the CLI's own
  // "cannot reach" message, nothing on stdout; then the refused submission must not have
  // reached the catalogue, and the daemon must still serve the trusting client.
  void expect_refused_before_the_daemon(const Process& refused) {
    EXPECT_EQ(refused.code, 5) << refused.out << refused.err;
    EXPECT_TRUE(contains(refused.err, "fourpop: cannot reach fourpopd at " + address_ +
                                          ": failed to connect to all addresses"))
        << refused.err;
    EXPECT_TRUE(refused.out.empty()) << refused.out;
    const auto listed = trusting("list --format csv");
    ASSERT_EQ(listed.code, 0) << listed.err;
    EXPECT_EQ(lines_of(listed.out).size(), 1u) << listed.out;  // header only: no job
  }

  std::unique_ptr<TempDir> temp_;
  fs::path dir_;
  std::string port_, address_;
  DaemonProcess daemon_;
};

TEST_F(ClientTls, TrustingTheCaSubmitsWaitsAndFindsTheOutcomeInTheCatalogue) {
  EXPECT_TRUE(contains(slurp(dir_ / "fourpopd.log"), "(port " + port_ + ", TLS,"))
      << "the daemon does not say it serves TLS:\n"
      << slurp(dir_ / "fourpopd.log");

  const auto submitted = trusting("submit --wait --format json " + kTiny);
  ASSERT_EQ(submitted.code, 0) << submitted.err;
  fourpop::v1::Outcome outcome;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(submitted.out, &outcome).ok())
      << submitted.out;
  const std::string job = outcome.job_id();
  ASSERT_FALSE(job.empty());
  EXPECT_GT(outcome.largest().mass_kg(), 0.0);

  const auto hit = trusting("query --filter velocity_mps=0.5:1.5 --format csv");
  ASSERT_EQ(hit.code, 0) << hit.err;
  const auto rows = lines_of(hit.out);
  ASSERT_EQ(rows.size(), 2u) << hit.out;
  EXPECT_EQ(rows[1].rfind(job + ",", 0), 0u) << rows[1];

  const auto shown = trusting("show " + job + " --format json");
  ASSERT_EQ(shown.code, 0) << shown.err;
  fourpop::v1::Outcome again;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(shown.out, &again).ok()) << shown.out;
  EXPECT_EQ(again.job_id(), job);
  EXPECT_EQ(again.largest().mass_kg(), outcome.largest().mass_kg());

  // The certificate's DNS name works as well as its IP address.
  const auto by_name =
      fourpop("--tls --ca-cert ca.crt --server localhost:" + port_ + " --token-file token health");
  EXPECT_EQ(by_name.code, 0) << by_name.err;
}

TEST_F(ClientTls, AClientOnTheSystemRootsIsRefusedAtTheHandshake) {
  const auto refused =
      fourpop("--tls --server " + address_ + " --token-file token submit " + kTiny);
  expect_refused_before_the_daemon(refused);
  EXPECT_TRUE(contains(refused.err, "handshake failed")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "certificate verify failed")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "pass its CA with --ca-cert FILE")) << refused.err;
}

TEST_F(ClientTls, AClientTrustingAnotherCaIsRefusedAtTheHandshake) {
  const auto refused = fourpop("--tls --ca-cert other-ca.crt --server " + address_ +
                               " --token-file token submit " + kTiny);
  expect_refused_before_the_daemon(refused);
  EXPECT_TRUE(contains(refused.err, "handshake failed")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "certificate verify failed")) << refused.err;
}

TEST_F(ClientTls, APlaintextClientIsRefused) {
  const auto refused = fourpop("--server " + address_ + " --token-file token submit " + kTiny);
  expect_refused_before_the_daemon(refused);
  EXPECT_TRUE(contains(refused.err, "connect with --tls --ca-cert FILE")) << refused.err;
}

// Mistakes in the client's own TLS flags are usage errors (exit 2) named as such, before any
// connection: a CA file given without --tls, and a CA file that holds no certificate (gRPC
// itself would only say "empty address list", exit 5).
TEST_F(ClientTls, CaCertFlagMistakesAreUsageErrors) {
  const auto without_tls =
      fourpop("--ca-cert ca.crt --server " + address_ + " --token-file token list");
  EXPECT_EQ(without_tls.code, 2) << without_tls.err;
  EXPECT_TRUE(contains(without_tls.err, "--ca-cert needs --tls")) << without_tls.err;
  const auto not_a_certificate =
      fourpop("--tls --ca-cert token --server " + address_ + " --token-file token list");
  EXPECT_EQ(not_a_certificate.code, 2) << not_a_certificate.err;
  EXPECT_TRUE(contains(not_a_certificate.err, "--ca-cert: 'token' holds no PEM certificate"))
      << not_a_certificate.err;
}

// Over TLS the token is checked by the daemon's metadata processor: trusting the CA is not
// enough on its own.
TEST_F(ClientTls, TrustingTheCaWithoutTheTokenIsUnauthenticated) {
  const auto refused = fourpop("--tls --ca-cert ca.crt --server " + address_ + " list");
  EXPECT_EQ(refused.code, 4) << refused.out << refused.err;
  EXPECT_TRUE(contains(refused.err, "refused")) << refused.err;
}

}  // namespace
