// SPDX-License-Identifier: MIT
// The kiosk's systemd heartbeat: the seam on a fake clock (READY once, WATCHDOG at half the
// interval, STOPPING once), the libsystemd notifier against a socket of ours standing in for
// systemd's, and the live kiosk (SDL dummy driver) sending all three under a watchdog.
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware_app/app/heartbeat.h"
#include "firmware_app/service/notify.h"

namespace sketchmo::kiosk {
namespace {

struct Sent {
  std::int64_t at_us;
  std::string state;
};

TEST(Heartbeat, ReadyOnceOnTheFirstFrameThenWatchdogAtHalfTheInterval) {
  std::vector<Sent> sent;
  std::int64_t now = 5'000'000;
  Heartbeat h(1'000'000, [&](const char* s) { sent.push_back({now, s}); });
  EXPECT_EQ(h.ping_interval_us(), 500'000);
  EXPECT_FALSE(h.ready_sent());
  // 60 Hz frames for 2.2 s.
  for (; now < 7'200'000; now += 16'667) h.FrameShown(now);
  ASSERT_GE(sent.size(), 2u);
  EXPECT_EQ(sent[0].state, "READY=1");
  EXPECT_EQ(sent[0].at_us, 5'000'000);
  EXPECT_TRUE(h.ready_sent());
  int readies = 0;
  std::vector<std::int64_t> pings;
  for (const Sent& s : sent) {
    if (s.state == "READY=1") ++readies;
    if (s.state == "WATCHDOG=1") pings.push_back(s.at_us);
  }
  EXPECT_EQ(readies, 1);
  // One with READY, then the first frame at or after each half interval: 5.0, 5.5, 6.0, 6.5, 7.0.
  ASSERT_EQ(pings.size(), 5u);
  EXPECT_EQ(pings[0], 5'000'000);
  for (std::size_t i = 1; i < pings.size(); ++i) {
    EXPECT_GE(pings[i] - pings[i - 1], 500'000) << i;
    EXPECT_LT(pings[i] - pings[i - 1], 500'000 + 16'667) << i;
  }
}

TEST(Heartbeat, AStalledLoopPingsOnceWhenItComesBack) {
  std::vector<Sent> sent;
  std::int64_t now = 0;
  Heartbeat h(2'000'000, [&](const char* s) { sent.push_back({now, s}); });
  h.FrameShown(now);
  now = 10'000'000;  // no frame for 10 s: systemd has restarted it by now; no burst to catch up
  h.FrameShown(now);
  h.FrameShown(now + 1);
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_EQ(sent[2].state, "WATCHDOG=1");
  EXPECT_EQ(sent[2].at_us, 10'000'000);
}

TEST(Heartbeat, NoWatchdogMeansReadyAndStoppingOnly) {
  std::vector<std::string> sent;
  Heartbeat h(0, [&](const char* s) { sent.push_back(s); });
  for (std::int64_t t = 0; t < 5'000'000; t += 16'667) h.FrameShown(t);
  h.Stopping();
  h.Stopping();
  h.FrameShown(6'000'000);
  EXPECT_EQ(sent, (std::vector<std::string>{"READY=1", "STOPPING=1"}));
}

TEST(Heartbeat, NothingAfterStopping) {
  std::vector<std::string> sent;
  Heartbeat h(1'000'000, [&](const char* s) { sent.push_back(s); });
  h.FrameShown(0);
  h.Stopping();
  h.FrameShown(3'000'000);
  EXPECT_EQ(sent, (std::vector<std::string>{"READY=1", "WATCHDOG=1", "STOPPING=1"}));
}

// A datagram socket where systemd's notify socket would be.
class FakeNotifySocket {
 public:
  FakeNotifySocket() {
    path_ = (std::filesystem::temp_directory_path() /
             ("sketchmo_notify_" + std::to_string(::getpid()) + ".sock"))
                .string();
    ::unlink(path_.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path_.copy(a.sun_path, sizeof a.sun_path - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~FakeNotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  bool bound() const { return bound_; }
  const std::string& path() const { return path_; }
  // Every message waiting, or arriving within `wait_ms`.
  void Drain(int wait_ms, std::vector<std::string>* out) const {
    pollfd p{fd_, POLLIN, 0};
    while (::poll(&p, 1, wait_ms) > 0) {
      char buf[512];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n <= 0) break;
      std::string m(buf, static_cast<std::size_t>(n));
      while (!m.empty() && m.back() == '\n') m.pop_back();
      out->push_back(m);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

TEST(ServiceNotify, ReadsTheWatchdogIntervalAndSendsToTheNotifySocket) {
  FakeNotifySocket sock;
  ASSERT_TRUE(sock.bound()) << sock.path();
  ::setenv("NOTIFY_SOCKET", sock.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  std::vector<std::string> got;
  if (ServiceNotifyBuiltIn()) {
    EXPECT_EQ(ServiceWatchdogUs(), 400'000);
    NotifyService("READY=1");
    sock.Drain(300, &got);
    EXPECT_EQ(got, (std::vector<std::string>{"READY=1"}));
    // Another process's watchdog is not ours.
    ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
    EXPECT_EQ(ServiceWatchdogUs(), 0);
  } else {
    // A build without libsystemd never claims a watchdog and sends nothing.
    EXPECT_EQ(ServiceWatchdogUs(), 0);
    NotifyService("READY=1");
    sock.Drain(200, &got);
    EXPECT_TRUE(got.empty());
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

#ifdef KIOSK_BINARY
// The messages the live kiosk (SDL dummy driver, no tablet) sends in `run_for` seconds on
// `bundle`, as systemd would see them under WatchdogSec=0.4; `exit_status` gets its status.
std::vector<std::string> LiveKioskMessages(const char* bundle, const char* run_for,
                                           int* exit_status) {
  std::vector<std::string> got;
  FakeNotifySocket sock;
  EXPECT_TRUE(sock.bound()) << sock.path();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) return got;
  if (pid == 0) {
    ::setenv("NOTIFY_SOCKET", sock.path().c_str(), 1);
    ::setenv("WATCHDOG_USEC", "400000", 1);
    ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    ::setenv("SDL_VIDEODRIVER", "dummy", 1);
    ::execl(KIOSK_BINARY, KIOSK_BINARY, "--bundle", bundle, "--windowed", "--width", "320",
            "--height", "200", "--device", "/nonexistent/event99", "--run-for", run_for,
            "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    sock.Drain(50, &got);
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(60)) {
      ::kill(pid, SIGKILL);
    }
  }
  sock.Drain(100, &got);
  *exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return got;
}

int Count(const std::vector<std::string>& got, const std::string& what) {
  return static_cast<int>(std::count(got.begin(), got.end(), what));
}

// READY once, a ping about every 0.2 s while it runs, STOPPING at the end.
TEST(ServiceNotify, LiveKioskSendsReadyWatchdogAndStopping) {
  if (!ServiceNotifyBuiltIn()) GTEST_FAIL() << "built without libsystemd: no notify to test";
  int status = -1;
  const std::vector<std::string> got = LiveKioskMessages(KIOSK_TEST_BUNDLE, "2", &status);
  EXPECT_EQ(status, 0);
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got.front(), "READY=1");
  EXPECT_EQ(got.back(), "STOPPING=1");
  EXPECT_EQ(Count(got, "READY=1"), 1);
  const int pings = Count(got, "WATCHDOG=1");
  std::printf("live kiosk: %d WATCHDOG=1 of %zu messages\n", pings, got.size());
  // 2 s of frames at one ping per 0.2 s: about 10 (+1 with READY); a slow shared machine may
  // show fewer frames, never more pings than that.
  EXPECT_GE(pings, 5);
  EXPECT_LE(pings, 12);
}

// With no usable bundle the out-of-order screen is the kiosk's service: it is ready, and its
// loop keeps the watchdog fed (so systemd does not restart it into the same error).
TEST(ServiceNotify, OutOfOrderKioskIsReadyAndFedToo) {
  if (!ServiceNotifyBuiltIn()) GTEST_FAIL() << "built without libsystemd: no notify to test";
  const std::string missing = (std::filesystem::temp_directory_path() /
                               ("sketchmo_no_bundle_" + std::to_string(::getpid())))
                                  .string();
  int status = -1;
  const std::vector<std::string> got = LiveKioskMessages(missing.c_str(), "1.5", &status);
  EXPECT_EQ(status, 0);
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got.front(), "READY=1");
  EXPECT_EQ(got.back(), "STOPPING=1");
  EXPECT_EQ(Count(got, "READY=1"), 1);
  EXPECT_GE(Count(got, "WATCHDOG=1"), 4);
}
#endif

}  // namespace
}  // namespace sketchmo::kiosk
