#pragma once
// Helpers shared by the tests.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace nsq::test {

/// Path of a file in the repository.
inline std::string source_path(const std::string& relative) {
  return std::string(NSQ_SOURCE_DIR) + "/" + relative;
}

inline std::string panda_urdf() {
  return source_path("assets/panda/panda.urdf");
}

/// Compares matrices elementwise: |a − b| ≤ tolerance, printing both and the difference.
template <typename A, typename B>
::testing::AssertionResult CompareMatrices(const Eigen::MatrixBase<A>& a,
                                           const Eigen::MatrixBase<B>& b, double tolerance) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  const double error = (a - b).cwiseAbs().maxCoeff();
  if (error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out << "max |a - b| = " << error << " > " << tolerance << "\na =\n"
      << a << "\nb =\n"
      << b << "\na - b =\n"
      << (a - b);
  return ::testing::AssertionFailure() << out.str();
}

/// A configuration drawn uniformly within [lower, upper] (seeded generator).
inline Eigen::VectorXd random_configuration(std::mt19937& rng, const Eigen::VectorXd& lower,
                                            const Eigen::VectorXd& upper) {
  Eigen::VectorXd q(lower.size());
  for (int i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(lower[i], upper[i]);
    q[i] = u(rng);
  }
  return q;
}

/// What a command printed (stdout and stderr together) and its exit status.
struct CommandResult {
  int status = -1;
  std::string output;
};

/// Runs the nsq binary built with the tests: `nsq ARGUMENTS`.
inline CommandResult run_nsq(const std::string& arguments) {
  const std::string command = std::string(NSQ_BINARY) + " " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  size_t read = 0;
  while ((read = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), read);
  }
  const int status = ::pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// How a process ended: its exit status, or the signal that ended it, and what it printed.
struct ProcessResult {
  bool exited = false;  ///< ended by exit() (not by a signal, not killed for time)
  int status = -1;      ///< exit status when `exited`
  int signal = 0;       ///< the signal that ended it, when it did not exit
  bool timed_out = false;
  double seconds = 0.0;  ///< wall-clock time until it ended
  std::string output;    ///< stdout and stderr together
};

/// Called while the child runs with its pid, what it has printed so far and the seconds since
/// it started (a test signals it from here).
using ProcessWatcher = std::function<void(pid_t, const std::string&, double)>;

/// Runs `program` with `arguments` (no shell), killing it with SIGKILL after `timeout_s`
/// seconds.
inline ProcessResult run_process(const std::string& program,
                                 const std::vector<std::string>& arguments, double timeout_s,
                                 const ProcessWatcher& watch = nullptr) {
  ProcessResult result;
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return result;
  const auto started = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const std::string& a : arguments)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (pid < 0) {
    ::close(pipe_fds[0]);
    return result;
  }
  ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  int status = 0;
  bool done = false;
  std::array<char, 4096> buffer;
  while (!done) {
    ssize_t got;
    while ((got = ::read(pipe_fds[0], buffer.data(), buffer.size())) > 0)
      result.output.append(buffer.data(), static_cast<size_t>(got));
    done = ::waitpid(pid, &status, WNOHANG) == pid;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!done && watch) watch(pid, result.output, elapsed);
    if (!done && elapsed > timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      result.timed_out = true;
      done = true;
    }
    if (!done) ::usleep(2000);
  }
  ssize_t got;
  while ((got = ::read(pipe_fds[0], buffer.data(), buffer.size())) > 0)
    result.output.append(buffer.data(), static_cast<size_t>(got));
  ::close(pipe_fds[0]);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!result.timed_out && WIFEXITED(status)) {
    result.exited = true;
    result.status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

/// Every file under `dir` (recursively), as paths relative to it; empty when it does not exist.
inline std::vector<std::string> files_under(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code error;
  if (!std::filesystem::exists(dir, error)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, error)) {
    files.push_back(std::filesystem::relative(entry.path(), dir).string());
  }
  return files;
}

/// "a,b,c" with full precision, for --q and similar options.
inline std::string join(const Eigen::VectorXd& values) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < values.size(); ++i)
    out << (i ? "," : "") << values[i];
  return out.str();
}

/// The Panda's ready pose (PANDA.md §1.2).
inline Eigen::VectorXd panda_ready() {
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  return q;
}

}  // namespace nsq::test
