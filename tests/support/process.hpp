#pragma once
// Test support for the tests that drive the `fourpop` and `fourpopd` binaries as processes: free
// loopback ports, a shell command's exit code and output, and a daemon started in the background
// and always stopped.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fourpop::testing {

// What a finished process left: its exit code (-1 when it did not exit normally) and output.
struct Process {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A loopback port nobody listens on: bound and released again.
inline int unused_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  const int port = ntohs(address.sin_port);
  close(fd);
  return port;
}

// `cd DIR && COMMAND </dev/null >DIR/out 2>DIR/err` through the shell: exit code and output.
inline Process run_in(const std::filesystem::path& dir, const std::string& command) {
  const std::string line = "cd '" + dir.string() + "' && " + command + " </dev/null >'" +
                           (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(line.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err")};
}

// fourpopd (or any binary) run in the background in `dir`, stdout and stderr in `log`. Ready when
// `healthy` answers true before the deadline; a process that exits during start-up fails at once.
// stop() sends SIGTERM and waits at most 15 s before SIGKILL, so a daemon stuck in shutdown fails
// its test instead of stalling the suite; the destructor stops it too.
class DaemonProcess {
 public:
  DaemonProcess() = default;
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;
  ~DaemonProcess() { stop(); }

  // Returns an empty string when ready, otherwise why not (with the log).
  std::string start(const std::filesystem::path& binary, const std::vector<std::string>& args,
                    const std::filesystem::path& dir, const std::filesystem::path& log,
                    const std::function<bool()>& healthy,
                    std::chrono::seconds deadline = std::chrono::seconds(30)) {
    log_ = log;
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(dir.c_str()) != 0) _exit(127);
      if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(127);
      std::vector<char*> argv{const_cast<char*>(binary.c_str())};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    if (pid_ < 0) return "fork failed";
    const auto until = std::chrono::steady_clock::now() + deadline;
    while (std::chrono::steady_clock::now() < until) {
      if (healthy()) return {};
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return binary.filename().string() + " exited during start-up:\n" + slurp(log);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return binary.filename().string() + " did not become healthy:\n" + slurp(log);
  }

  // The exit status after SIGTERM: true when it exited with code 0 (false if never started).
  bool stop() {
    if (pid_ <= 0) return false;
    kill(pid_, SIGTERM);
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > until) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  bool running() const { return pid_ > 0; }
  std::string log() const { return slurp(log_); }

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_;
};

}  // namespace fourpop::testing
