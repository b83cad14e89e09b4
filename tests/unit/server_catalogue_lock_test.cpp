// One daemon per catalogue (server/src/catalogue/catalogue_lock.hpp): a second lock on the same
// catalogue, however its path is spelt, is refused naming the holder's pid and address; the lock
// is free again once its holder goes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "catalogue/catalogue_lock.hpp"
#include "support/fixtures.hpp"
#include "support/temp_dir.hpp"

namespace fourpop::catalogue {
namespace {

using testing::TempDir;

// The message a second CatalogueLock on `path` is refused with ("" when it was granted).
std::string refusal(const std::string& path) {
  try {
    CatalogueLock second(path, "listening on 127.0.0.1:2");
    return {};
  } catch (const std::runtime_error& error) {
    return error.what();
  }
}

TEST(CatalogueLock, ASecondHolderIsRefusedNamingTheFirst) {
  TempDir dir;
  const std::string db = dir.file("c.db");
  CatalogueLock first(db, "listening on 127.0.0.1:1");
  EXPECT_EQ(first.path(), std::filesystem::canonical(dir.path()).string() + "/c.db.lock");
  const std::string why = refusal(db);
  ASSERT_FALSE(why.empty()) << "a second lock on " << db << " was granted";
  EXPECT_NE(why.find("in use by another fourpopd"), std::string::npos) << why;
  EXPECT_NE(why.find("pid " + std::to_string(getpid())), std::string::npos) << why;
  EXPECT_NE(why.find("listening on 127.0.0.1:1"), std::string::npos) << why;
  EXPECT_NE(why.find("c.db.lock"), std::string::npos) << why;
  // The record names the bound port once it is known.
  first.describe_holder("listening on 127.0.0.1:0 (port 4242)");
  EXPECT_NE(refusal(db).find("(port 4242)"), std::string::npos) << refusal(db);
}

TEST(CatalogueLock, OtherSpellingsAndSymbolicLinksOfTheCatalogueShareTheLock) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "sub");
  const std::string db = dir.file("c.db");
  std::filesystem::create_symlink(db, dir.path() / "link.db");
  CatalogueLock first(db, "listening on 127.0.0.1:1");
  EXPECT_FALSE(refusal(dir.file("sub/../c.db")).empty());
  EXPECT_FALSE(refusal(dir.file("./c.db")).empty());
  EXPECT_FALSE(refusal(dir.file("link.db")).empty());  // dangling: c.db does not exist yet
  std::filesystem::create_symlink("sub/../link.db", dir.path() / "link-to-link.db");
  EXPECT_FALSE(refusal(dir.file("link-to-link.db")).empty());
  std::ofstream(db) << "";
  EXPECT_FALSE(refusal(dir.file("link.db")).empty());  // and once it does
  EXPECT_TRUE(refusal(dir.file("other.db")).empty());  // another catalogue is not held
}

TEST(CatalogueLock, TheLockIsFreeOnceItsHolderGoesAndTheFileStays) {
  TempDir dir;
  const std::string db = dir.file("c.db");
  { CatalogueLock first(db, "listening on 127.0.0.1:1"); }
  EXPECT_TRUE(std::filesystem::exists(db + ".lock"));
  EXPECT_TRUE(refusal(db).empty());
  // A process killed with SIGKILL: the kernel drops its lock.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The parent's probes hold the lock for a moment each: retry until this process has it.
    for (int attempt = 0; attempt < 5000; ++attempt) {
      try {
        CatalogueLock held(db, "listening on child");
        pause();
      } catch (const std::runtime_error&) {
        usleep(1000);
      }
    }
    _exit(1);
  }
  const std::string holder = "pid " + std::to_string(child);
  ASSERT_TRUE(testing::eventually([&] { return refusal(db).find(holder) != std::string::npos; }))
      << refusal(db);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(refusal(db).empty()) << refusal(db);
}

TEST(CatalogueLock, AnUnopenableLockFileIsAnErrorNamingIt) {
  try {
    CatalogueLock lock("/proc/no-such-dir/c.db", "x");
    FAIL() << "locked a catalogue in /proc";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("c.db.lock"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace fourpop::catalogue
