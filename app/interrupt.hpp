// SIGINT / SIGTERM during a run: the handler only records the signal (nothing else is
// async-signal-safe); the step loop checks it after every step, writes a checkpoint at the end
// of that step and stops with Interrupted, which the command line turns into exit status
// 128 + signal (130 for SIGINT, 143 for SIGTERM). The handler is one-shot: a second signal
// gets the default action and stops the process at once (the previous checkpoint, written
// atomically, stays intact).
#pragma once
#include <stdexcept>
#include <string>

namespace rolldem {

void install_interrupt_handlers();
// The signal received since install_interrupt_handlers (0 if none).
int pending_interrupt();
// "SIGINT", "SIGTERM", or "signal N".
std::string signal_name(int signal);

class Interrupted : public std::runtime_error {
public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }
  int exit_status() const { return 128 + signal_; }

private:
  int signal_;
};

} // namespace rolldem
