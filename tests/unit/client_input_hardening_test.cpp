// Client-side input edges: numbers on the command line are decimal (no hex, no empty value, no
// inf/nan), --spacing 0 is refused, --filter takes ±inf as an open end and refuses NaN, and spec
// files are capped and must be regular files; echoed input is short and printable. Each test
// failed before the fix.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "exit_codes.hpp"
#include "fourpop/error.hpp"
#include "numbers.hpp"
#include "query_flags.hpp"
#include "spec_flags.hpp"
#include "support/fixtures.hpp"

namespace fourpop::client {
namespace {

struct CliResult {
  int code;
  std::string out, err;
};

CliResult run(std::vector<std::string> args) {
  std::vector<const char*> argv{"fourpop"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(int(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A local run that would start simulating if the flags were accepted: every test here expects
// it to be refused before that.
std::vector<std::string> run_args(std::vector<std::string> extra) {
  std::vector<std::string> args{"run",   "--target-radius", "0.03", "--projectile-radius",
                                "0.015", "--end-time",      "0.002"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(ClientDecimal, AcceptsDecimalFloatingPointOnly) {
  for (const char* good : {"0", "5", "-3", "+2.5", "2.", ".5", "1e-3", "1E+3", "0.0026"})
    EXPECT_TRUE(parse_decimal(good).has_value()) << good;
  EXPECT_EQ(*parse_decimal("+2.5"), 2.5);
  EXPECT_EQ(*parse_decimal("1e-3"), 1e-3);
  for (const char* bad : {"", " 1", "1 ", "0x10", "0X1p3", "inf", "-inf", "nan", "NaN", "1e", "e5",
                          ".", "-", "1,5", "1.2.3", "5m", "1e999", "-1e999", "1e-999"}) {
    std::string why;
    EXPECT_FALSE(parse_decimal(bad, &why).has_value()) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(ClientDecimal, SpecFlagsRefuseEmptyHexAndNonFiniteNamingTheFlag) {
  for (const char* bad : {"", "0x10", "inf", "nan", "1e999", "16abc"}) {
    const auto result = run(run_args({"--velocity", bad}));
    EXPECT_EQ(result.code, 2) << "'" << bad << "'";
    EXPECT_TRUE(contains(result.err, "--velocity")) << result.err;
  }
  const auto spacing = run(run_args({"--velocity", "1", "--spacing", "0x1p-8"}));
  EXPECT_EQ(spacing.code, 2);
  EXPECT_TRUE(contains(spacing.err, "--spacing")) << spacing.err;
  const auto timeout = run({"--timeout", "0x10", "health"});
  EXPECT_EQ(timeout.code, 2);
  EXPECT_TRUE(contains(timeout.err, "--timeout")) << timeout.err;
  const auto sweep = run({"sweep", "--velocities", "1,0x10", "--target-radius", "0.03"});
  EXPECT_EQ(sweep.code, 2);
  EXPECT_TRUE(contains(sweep.err, "--velocities")) << sweep.err;
}

// --timeout of about 9.2e15 s or more overflowed the deadline, so every call failed at once with
// exit 5; 0 was refused with a 309-digit range. It is bounded to [0.001, 86400] s (a millisecond
// to a day) and the refusal says the bound in a short message.
TEST(ClientDecimal, TimeoutIsBoundedAndTheRefusalSaysTheBound) {
  for (const char* bad : {"0", "-1", "1e-9", "86401", "9.2e15", "1e300"}) {
    const auto result = run({"--timeout", bad, "--server", "127.0.0.1:1", "health"});
    EXPECT_EQ(result.code, 2) << bad << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "--timeout")) << result.err;
    EXPECT_TRUE(contains(result.err, "[0.001, 86400] s")) << result.err;
    EXPECT_LT(result.err.size(), 300u) << result.err;
  }
  // At the bound the call is made: nothing listens on port 1, so it is unreachable (exit 5).
  const auto longest = run({"--timeout", "86400", "--server", "127.0.0.1:1", "health"});
  EXPECT_EQ(longest.code, 5) << longest.err;
  EXPECT_TRUE(contains(longest.err, "cannot reach")) << longest.err;
}

TEST(ClientDecimal, IntegerFlagsRefuseHexOctalAndEmptyNamingTheFlag) {
  for (const char* bad : {"0x10", "010x", "", "1.5", "4e2"}) {
    const auto priority = run({"submit", "--priority", bad, "--target-radius", "0.03"});
    EXPECT_EQ(priority.code, 2) << "'" << bad << "'";
    EXPECT_TRUE(contains(priority.err, "--priority")) << priority.err;
  }
  const auto limit = run({"query", "--limit", "0x10"});
  EXPECT_EQ(limit.code, 2);
  EXPECT_TRUE(contains(limit.err, "--limit")) << limit.err;
  const auto threads = run(run_args({"--velocity", "1", "--threads", "0x2"}));
  EXPECT_EQ(threads.code, 2);
  EXPECT_TRUE(contains(threads.err, "--threads")) << threads.err;
}

TEST(ClientDecimal, IntegerLeadingZerosAreDecimalNotOctal) {
  CLI::App app{"test"};
  int value = 0;
  app.add_option("--n", value)->transform(decimal_integer());
  for (const auto& [text, expected] : std::vector<std::pair<std::string, int>>{
           {"010", 10}, {"-007", -7}, {"0", 0}, {"000", 0}, {"+5", 5}}) {
    const char* argv[] = {"test", "--n", text.c_str()};
    app.parse(3, argv);
    EXPECT_EQ(value, expected) << text;
  }
}

TEST(ClientDecimal, MaterialOverrideValuesAreDecimal) {
  const auto result =
      run(run_args({"--velocity", "1", "--material-override", "bulk_modulus_rbd_pa=0x10"}));
  EXPECT_EQ(result.code, 2);
  EXPECT_TRUE(contains(result.err, "--material-override bulk_modulus_rbd_pa")) << result.err;
}

TEST(ClientSpacing, AnExplicitZeroIsRefusedAndUnsetMeansTheDefault) {
  for (const char* bad : {"0", "-0", "0.0", "-0.001"}) {
    const auto result = run(run_args({"--velocity", "1", "--spacing", bad}));
    EXPECT_EQ(result.code, 2) << bad;
    EXPECT_TRUE(contains(result.err, "--spacing")) << result.err;
  }
  SpecFlags flags;
  flags.target_radius_m = 0.03;
  const auto spec = build_spec(flags);
  ASSERT_TRUE(spec.has_lattice_spacing_m());
  EXPECT_EQ(spec.lattice_spacing_m(), kDefaultLatticeSpacing_m);
}

TEST(ClientFilterBounds, InfinityIsAnOpenEndAndNanIsRefusedNamingTheField) {
  auto f = parse_filter("velocity_mps=0:inf");
  EXPECT_TRUE(f.has_min());
  EXPECT_EQ(f.min(), 0.0);
  EXPECT_FALSE(f.has_max());
  f = parse_filter("velocity_mps=-inf:");
  EXPECT_FALSE(f.has_min());
  EXPECT_FALSE(f.has_max());
  f = parse_filter("velocity_mps=:inf");
  EXPECT_FALSE(f.has_min() || f.has_max());
  f = parse_filter("velocity_mps=-Infinity:+INF");
  EXPECT_FALSE(f.has_min() || f.has_max());
  for (const char* bad :
       {"velocity_mps=nan:", "velocity_mps=:nan", "velocity_mps=nan", "velocity_mps=NaN:1",
        "velocity_mps=inf:", "velocity_mps=:-inf", "velocity_mps=inf",
        "velocity_mps=0x10:", "velocity_mps=:0x10", "velocity_mps=1e999:"}) {
    try {
      parse_filter(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const CommandError& e) {
      EXPECT_EQ(e.code(), ExitCode::usage) << bad;
      EXPECT_TRUE(contains(e.what(), "velocity_mps")) << e.what();
    }
  }
  try {
    parse_filter("velocity_mps=nan:");
  } catch (const CommandError& e) {
    EXPECT_TRUE(contains(e.what(), "NaN")) << e.what();
  }
}

TEST(ClientSpecFile, DevZeroAndFifosAreRefusedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const auto zero = run(run_args({"--velocity", "1", "--spec", "/dev/zero"}));
  EXPECT_EQ(zero.code, 2);
  EXPECT_TRUE(contains(zero.err, "not a regular file")) << zero.err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));

  testing::TempDir dir;
  const std::string fifo = dir.file("spec.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(read_spec_file(fifo), CommandError);  // would block forever if it were opened
}

TEST(ClientSpecFile, AFileAboveOneMebibyteIsRefusedBeforeItIsRead) {
  testing::TempDir dir;
  const std::string path = dir.file("big.json");
  {
    std::ofstream out(path);
    out << "{\"velocity_mps\": 1" << std::string(kMaxSpecFileBytes, ' ') << "}";
  }
  try {
    read_spec_file(path);
    FAIL() << "a file above the cap was read";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.code(), ExitCode::usage);
    EXPECT_TRUE(contains(e.what(), std::to_string(kMaxSpecFileBytes))) << e.what();
  }
  // Exactly at the cap is fine.
  std::filesystem::resize_file(path, kMaxSpecFileBytes);
  EXPECT_EQ(read_spec_file(path).size(), kMaxSpecFileBytes);
}

TEST(ClientSpecFile, StrictJsonErrorsReachTheUserNamingTheKey) {
  testing::TempDir dir;
  const std::string path = dir.file("spec.json");
  {
    std::ofstream out(path);
    out << "{\"target\": {\"radius_m\": 0.03, \"filling_factor\": 0.35},\n"
           " \"velocity_mps\": 1, \"velocity_mps\": 2}\n";
  }
  const auto result = run({"run", "--spec", path});
  EXPECT_EQ(result.code, 2);
  EXPECT_TRUE(contains(result.err, "velocity_mps")) << result.err;
  EXPECT_TRUE(contains(result.err, "duplicate")) << result.err;
  EXPECT_TRUE(contains(result.err, "line 2")) << result.err;
}

// What a message echoes is short and printable: a 20 KB --material-override or --class was echoed
// whole, a NUL in a name cut the message there (what() is a C string), random bytes in a spec
// file came back raw, and an unknown command was not named.
TEST(ClientMessages, EchoedInputIsShortPrintableAndWhole) {
  const std::string huge(20000, 'n');
  for (const auto& args :
       {run_args({"--velocity", "1", "--material-override", huge}),
        run_args({"--velocity", "1", "--material-override", huge + "=0x1"}),
        std::vector<std::string>{"query", "--server", "127.0.0.1:1", "--class", huge}}) {
    const auto result = run(args);
    EXPECT_EQ(result.code, 2) << result.err.substr(0, 200);
    EXPECT_LT(result.err.size(), 600u) << result.err.substr(0, 200);
    EXPECT_TRUE(contains(result.err, "20000 bytes")) << result.err.substr(0, 300);
  }

  const auto unknown = run({"--server", "127.0.0.1:1", "frobnicate"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(contains(unknown.err, "unknown command 'frobnicate'")) << unknown.err;
  EXPECT_TRUE(contains(unknown.err, "submit")) << unknown.err;

  testing::TempDir dir;
  const std::string body =
      R"("target": {"radius_m": 0.03, "filling_factor": 0.35}, "projectile": {"radius_m": 0.015,
      "filling_factor": 0.35}, "velocity_mps": 1, "end_time_s": 0.001)";
  const std::string nul = dir.file("nul.json");
  std::ofstream(nul) << R"({"material": {"preset": "ab\u0000cdef"}, )" << body << "}";
  auto result = run({"run", "--spec", nul});
  EXPECT_EQ(result.code, 2);
  EXPECT_TRUE(contains(result.err, "unknown preset 'ab\\x00cdef' (allowed: ")) << result.err;
  const std::string nul_override = dir.file("nul-override.json");
  std::ofstream(nul_override) << R"({"material": {"overrides": {"k\u0000x": 1}}, )" << body << "}";
  result = run({"run", "--spec", nul_override});
  EXPECT_EQ(result.code, 2);
  EXPECT_TRUE(contains(result.err, "material.overrides.k\\x00x: unknown material parameter"))
      << result.err;

  const std::string random = dir.file("random.json");
  {
    std::ofstream out(random, std::ios::binary);
    for (int i = 0; i < 256; ++i) out << static_cast<char>((i * 167 + 13) % 256);
  }
  result = run({"run", "--spec", random});
  EXPECT_EQ(result.code, 2);
  std::string without_newlines = result.err;
  std::erase(without_newlines, '\n');
  EXPECT_EQ(printable(without_newlines), without_newlines) << result.err;
}

}  // namespace
}  // namespace fourpop::client
