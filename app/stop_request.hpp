// A stop asked for by a signal (SIGTERM from a batch scheduler running out of time, SIGINT
// from Ctrl-C): the CLI lets the running motion runs save a checkpoint and stop, and starts
// no new task, so that the same command continues where it stopped. A second signal stops
// at once (the handler is installed for one signal only).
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
