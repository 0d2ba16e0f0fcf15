#include "interrupt.h"

#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

namespace warpkit::cli {

namespace {

std::atomic<bool> g_cancel{false};

/// How long a cancelled command may take to notice the flag before the watchdog ends it.
constexpr suseconds_t kWatchdogMicroseconds = 400'000;

void on_watchdog(int) {
  static const char message[] = "warpkit: interrupted\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(130);
}

void on_interrupt(int) {
  g_cancel.store(true);
  ::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
  ::signal(SIGALRM, on_watchdog);
  itimerval timer{};
  timer.it_value.tv_usec = kWatchdogMicroseconds;
  ::setitimer(ITIMER_REAL, &timer, nullptr);
}

}  // namespace

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
}

RunOptions run_options(ProgressPrinter* printer) {
  RunOptions run;
  run.cancel = &g_cancel;
  Progress shown = printer ? printer->callback() : Progress{};
  const char* at = std::getenv("WARPKIT_TEST_INTERRUPT_AT");
  if (!at || !*at) {
    run.progress = std::move(shown);
    return run;
  }
  const std::string stage = at;
  run.progress = [shown, stage](double fraction, const char* name) {
    if (stage == name && !g_cancel.load()) ::raise(SIGINT);
    if (shown) shown(fraction, name);
  };
  return run;
}

}  // namespace warpkit::cli
