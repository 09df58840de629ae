// A stop asked for by a signal (SIGTERM from a batch scheduler running out of time, SIGINT
// from Ctrl-C): the CLI lets the running motion runs save a checkpoint (the same command
// continues from it) and steady solves save their state (`restart = true` continues from
// it), each at its next step, and starts no new task. A second signal stops at once (the
// handler is installed for one signal only).
//
// Signals are process-wide, so this is the one piece of process-global state of the CLI; the
// libraries only see a std::function<bool()> (motion::RunSettings::stop_requested).
#pragma once

namespace dynstab::app {

/// Installs the handler for SIGTERM and SIGINT (once per process).
void install_stop_handlers();
/// Whether a stop signal has arrived.
bool stop_requested();
/// The signal that asked for the stop (0: none).
int stop_signal();

}  // namespace dynstab::app
