// SIGINT / SIGTERM for the command line: the first one sets a flag that every run session reads
// after each physics step (it then ends the run as "interrupted", with whole rows only); a second
// one ends the process at once (the default action).
#pragma once

namespace slung::io {

// Installs the handlers (idempotent).
void install_interrupt_handlers();
// The signal received (SIGINT, SIGTERM), or 0.
int interrupt_signal();
// Sets the flag as a signal would (tests, front ends); 0 clears it.
void request_interrupt(int sig);
// "SIGINT", "SIGTERM", "signal N".
const char* signal_name(int sig);

}  // namespace slung::io
