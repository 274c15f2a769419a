#include "InterruptSignals.hpp"

namespace flexdyn::cli {

namespace {

volatile std::sig_atomic_t received = 0;

void onSignal(int signal) {
  received = signal; // SA_RESETHAND: the next one takes the default action
}

} // namespace

InterruptSignals::InterruptSignals() {
  received = 0;
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &previousInt_);
  sigaction(SIGTERM, &action, &previousTerm_);
}

InterruptSignals::~InterruptSignals() {
  sigaction(SIGINT, &previousInt_, nullptr);
  sigaction(SIGTERM, &previousTerm_, nullptr);
}

const volatile std::sig_atomic_t* InterruptSignals::flag() const {
  return &received;
}

int InterruptSignals::exitCode() const {
  return 128 + received;
}

} // namespace flexdyn::cli
