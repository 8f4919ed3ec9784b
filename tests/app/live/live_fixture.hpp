#pragma once
// The live window for real, shared by the live tests: an Xvfb display per test suite, children
// running `sensei` with their output in files, xdotool on the test display.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "../cli/run_sensei.hpp"

namespace sensei::app::live::testing {

using sensei::testing::scratch;
using sensei::testing::slurp;

inline std::size_t line_count(const std::string& file) {
  const std::string text = slurp(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Waits (up to a minute) until the recording in `file` has `steps` step records on disk: the
// simulation is built and stepping, so keys from now on act on it.
inline bool wait_for_steps(const std::string& file, std::size_t steps) {
  for (int i = 0; i < 1200; ++i) {
    if (line_count(file) >= steps + 1) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Holds on until at least `min_wall` has passed and the recording in `file` has `steps` more
// step records than when called, or has had no new step for 10 s (the take ended), up to five
// minutes more: a key held for this long was seen held by the simulation however slowly the
// machine runs (a sanitized build under load draws a frame in over a second and simulates
// contact at a fifth of real time).
inline bool hold_for(const std::string& file, std::chrono::milliseconds min_wall,
                     std::size_t steps) {
  const std::size_t from = line_count(file);
  std::this_thread::sleep_for(min_wall);
  std::size_t last = line_count(file);
  int still = 0;  // polls (50 ms each) without a new step
  for (int i = 0; i < 6000; ++i) {
    const std::size_t now = line_count(file);
    if (now >= from + steps) return true;
    still = now == last ? still + 1 : 0;
    last = now;
    // No step for 10 s after steps were seen: the take ended (its target, its summary).
    if (still >= 200 && now > from) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

inline bool have(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

struct Result {
  int exit_code = -1;
  std::string out, err;
};

// A child running `command` under /bin/sh with stdout and stderr to files.
class Child {
 public:
  explicit Child(const std::string& command) {
    static int counter = 0;
    base_ = scratch() + "/child" + std::to_string(++counter);
    const std::string full = command + " >'" + base_ + ".out' 2>'" + base_ + ".err' </dev/null";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  // Waits up to `seconds`; kills the child (and its group) when it takes longer.
  Result wait(double seconds) {
    Result r;
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > until) {
        ::kill(-pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        done_ = true;
        r.err = "timed out after " + std::to_string(seconds) + " s; " + slurp(base_ + ".err");
        return r;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    done_ = true;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(base_ + ".out");
    r.err = slurp(base_ + ".err");
    return r;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  std::string base_;
};

inline Result run(const std::string& command, double seconds = 300) {
  return Child(command).wait(seconds);
}

inline const std::string kSensei = std::string("'") + SENSEI_BINARY + "'";

class LiveWindowTest : public ::testing::Test {
 protected:
  // True when display `n` is taken here or by anyone sharing this network namespace (X servers
  // also listen on the abstract socket "@/tmp/.X11-unix/X<n>", which clients try first).
  static bool display_taken(int n) {
    if (std::filesystem::exists("/tmp/.X" + std::to_string(n) + "-lock")) return true;
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    const std::string name = "/tmp/.X11-unix/X" + std::to_string(n);
    std::memcpy(address.sun_path + 1, name.data(), name.size());
    const bool taken =
        ::connect(fd, reinterpret_cast<const sockaddr*>(&address),
                  static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size())) == 0;
    ::close(fd);
    return taken;
  }
  // One Xvfb for the suite on a display nobody uses; it writes the number to a pipe when ready.
  static void SetUpTestSuite() {
    if (!have("Xvfb") || !have("xdotool")) return;
    int number = 200 + static_cast<int>(::getpid() % 3000);
    while (display_taken(number)) ++number;
    int fds[2];
    if (::pipe(fds) != 0) return;
    xvfb_ = ::fork();
    if (xvfb_ == 0) {
      ::close(fds[0]);
      ::dup2(fds[1], 1);  // Xvfb writes the display number to stdout when it is ready
      ::close(fds[1]);
      const int log = ::open((scratch() + "/xvfb.log").c_str(), O_WRONLY | O_CREAT, 0644);
      ::dup2(log, 2);
      const std::string display = ":" + std::to_string(number);
      ::execlp("Xvfb", "Xvfb", display.c_str(), "-displayfd", "1", "-screen", "0", "1280x1024x24",
               "-nolisten", "tcp", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    pollfd p{fds[0], POLLIN, 0};
    char text[32] = {0};
    // Read up to the newline, and keep the pipe open: Xvfb exits when it cannot write it all.
    std::size_t got = 0;
    while (got < sizeof text - 1 && ::poll(&p, 1, 30000) == 1) {
      const ssize_t n = ::read(fds[0], text + got, sizeof text - 1 - got);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
      if (std::string(text, got).find('\n') != std::string::npos) {
        display_ = ":" + std::to_string(std::atoi(text));
        break;
      }
    }
    pipe_ = fds[0];
  }
  static void TearDownTestSuite() {
    if (xvfb_ > 0) {
      ::kill(xvfb_, SIGTERM);
      ::waitpid(xvfb_, nullptr, 0);
    }
    if (pipe_ >= 0) ::close(pipe_);
    display_.clear();
    xvfb_ = pipe_ = -1;
  }
  void SetUp() override {
    if (display_.empty()) GTEST_SKIP() << "needs Xvfb and xdotool";
  }
  std::string env() const { return "DISPLAY=" + display_ + " "; }
  // Runs xdotool on the test display; true on success.
  bool xdotool(const std::string& args) const {
    return std::system((env() + "xdotool " + args + " >/dev/null 2>&1").c_str()) == 0;
  }
  // The id of the window whose title contains `title`, waiting up to a minute.
  std::string window(const std::string& title) const {
    const Result r =
        run(env() + "timeout 60 xdotool search --sync --onlyvisible --name '" + title + "'", 70);
    std::string id = r.out.substr(0, r.out.find('\n'));
    return id;
  }
  inline static std::string display_;
  inline static pid_t xvfb_ = -1;
  inline static int pipe_ = -1;
};

}  // namespace sensei::app::live::testing
