#pragma once
// Test support for the tests that drive the `fourpop` and `fourpopd` binaries as processes: free
// ports, a command's exit code and output (through the shell, or exec'd with an environment of
// its own), and a daemon started in the background and always stopped.
#include <fcntl.h>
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
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "support/temp_dir.hpp"

namespace fourpop::testing {

using Environment = std::map<std::string, std::string>;

// What a finished process left: its exit code and output (and, from run_process, the command).
struct Process {
  int code = -1;
  std::string out, err;
  std::string command;
  std::string describe() const {
    return "`" + command + "` exited " + std::to_string(code) + "\nstdout:\n" + out +
           "\nstderr:\n" + err;
  }
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string join(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& word : words) line += (line.empty() ? "" : " ") + word;
  return line;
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

// A port nobody listens on at `address` (loopback, or INADDR_ANY for a daemon that binds every
// interface): bound and released again.
inline int unused_port(in_addr_t address_host_order = INADDR_LOOPBACK) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(address_host_order);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    if (fd >= 0) close(fd);
    throw std::runtime_error("cannot find a free port");
  }
  const int port = ntohs(address.sin_port);
  close(fd);
  return port;
}

// The exit code as a shell reports it: 128 + signal for a killed process.
inline int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Forks and execs argv (looked up in PATH) in `cwd` (empty = here) with stdin from /dev/null and
// stdout and stderr in files (the same file for both is fine). env == nullopt inherits this
// process's environment; otherwise the child gets exactly `env`, as a container or a unit would.
inline pid_t spawn(const std::vector<std::string>& argv, const std::optional<Environment>& env,
                   const std::filesystem::path& cwd, const std::filesystem::path& out_file,
                   const std::filesystem::path& err_file) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  if (env)
    for (const auto& [key, value] : *env) env_strings.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0600);
    const int err = err_file == out_file
                        ? out
                        : open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0600);
    if (in < 0 || out < 0 || err < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    if (env)
      execvpe(args[0], args.data(), envp.data());
    else
      execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// The wait status once `pid` exits, or nullopt when `timeout` passes first (it is still running).
inline std::optional<int> wait_for(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 || std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Runs argv (see spawn) to its end and returns its exit code and output; after `timeout` it is
// killed and the code is 124, as timeout(1) reports.
inline Process run_process(const std::vector<std::string>& argv,
                           const std::optional<Environment>& env = {},
                           const std::filesystem::path& cwd = {},
                           std::chrono::seconds timeout = std::chrono::seconds(120));

// `cd DIR && COMMAND </dev/null >DIR/out 2>DIR/err` through the shell: exit code and output.
inline Process run_in(const std::filesystem::path& dir, const std::string& command) {
  const std::string line = "cd '" + dir.string() + "' && " + command + " </dev/null >'" +
                           (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(line.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err"),
          command};
}

// fourpopd (or any binary) run in the background. start() waits until `healthy` answers true
// before the deadline (a process that exits during start-up fails at once); launch() only starts
// it. stop() sends SIGTERM and waits at most 15 s before SIGKILL, so a daemon stuck in shutdown
// fails its test instead of stalling the suite; the destructor stops it too.
class DaemonProcess {
 public:
  DaemonProcess() = default;
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;
  ~DaemonProcess() { stop(); }

  // Starts argv (see spawn) with stdout in `out_file` and stderr in `err_file`.
  void launch(std::vector<std::string> argv, const std::optional<Environment>& env,
              const std::filesystem::path& cwd, const std::filesystem::path& out_file,
              const std::filesystem::path& err_file) {
    argv_ = std::move(argv);
    out_ = out_file;
    err_ = err_file;
    status_.reset();
    pid_ = spawn(argv_, env, cwd, out_, err_);
  }

  // Runs `binary args` in `dir`, stdout and stderr in `log`; returns an empty string when ready,
  // otherwise why not (with the log).
  std::string start(const std::filesystem::path& binary, const std::vector<std::string>& args,
                    const std::filesystem::path& dir, const std::filesystem::path& log,
                    const std::function<bool()>& healthy,
                    std::chrono::seconds deadline = std::chrono::seconds(30)) {
    std::vector<std::string> argv{binary.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    launch(std::move(argv), std::nullopt, dir, log, log);
    const auto until = std::chrono::steady_clock::now() + deadline;
    while (std::chrono::steady_clock::now() < until) {
      if (healthy()) return {};
      if (exited()) return binary.filename().string() + " exited during start-up:\n" + log_text();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return binary.filename().string() + " did not become healthy:\n" + log_text();
  }

  // The wait status once it has exited by itself (nullopt while it runs or if never started).
  std::optional<int> exited() {
    if (pid_ > 0) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        status_ = status;
      }
    }
    return status_;
  }

  // Blocks until it exits; its exit code (as exit_code_of).
  int wait_exit() {
    if (pid_ > 0) {
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = -1;
      status_ = status;
    }
    return status_ ? exit_code_of(*status_) : -1;
  }

  // SIGTERM, as docker stop, kubelet and systemctl stop send; SIGKILL after `grace`. Returns the
  // wait status and whether it stopped within the grace period.
  std::pair<int, bool> terminate(std::chrono::seconds grace) {
    if (const auto status = exited()) return {*status, true};
    if (pid_ <= 0) return {-1, false};
    kill(pid_, SIGTERM);
    auto status = wait_for(pid_, grace);
    const bool in_time = status.has_value();
    if (!status) {
      kill(pid_, SIGKILL);
      int killed = 0;
      waitpid(pid_, &killed, 0);
      status = killed;
    }
    pid_ = -1;
    status_ = *status;
    return {*status, in_time};
  }

  // SIGKILL, as a crash or the OOM killer would end it.
  void kill9() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    status_ = status;
  }

  // SIGTERM within 15 s: true when it exited with code 0 (false if it was not running).
  bool stop() {
    if (pid_ <= 0) return false;
    const auto [status, in_time] = terminate(std::chrono::seconds(15));
    return in_time && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }  // -1 when not running

  // Its exit code once it exits by itself within `timeout`; nullopt (and it is stopped) when it
  // is still running then, as a daemon that should have refused to start but serves would be.
  std::optional<int> exit_within(std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (const auto status = exited()) return exit_code_of(*status);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (const auto status = exited()) return exit_code_of(*status);
    stop();
    return std::nullopt;
  }

  // What it wrote (stdout and stderr, once when they share a file).
  std::string log_text() const { return out_ == err_ ? slurp(out_) : slurp(out_) + slurp(err_); }
  // The command line and its output, for a failure message.
  std::string log() const {
    if (out_ == err_) return log_text();
    return "started as: " + join(argv_) + "\nits stdout:\n" + slurp(out_) + "\nits stderr:\n" +
           slurp(err_);
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::vector<std::string> argv_;
  std::filesystem::path out_, err_;
};

inline Process run_process(const std::vector<std::string>& argv,
                           const std::optional<Environment>& env, const std::filesystem::path& cwd,
                           std::chrono::seconds timeout) {
  TempDir io;
  const pid_t pid = spawn(argv, env, cwd, io.path() / "out", io.path() / "err");
  Process result;
  result.command = join(argv);
  const auto status = wait_for(pid, timeout);
  if (!status) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    result.code = 124;
    result.err = "timed out after " + std::to_string(timeout.count()) + " s\n";
  } else {
    result.code = exit_code_of(*status);
  }
  result.out = slurp(io.path() / "out");
  result.err += slurp(io.path() / "err");
  return result;
}

}  // namespace fourpop::testing
