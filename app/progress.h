// Progress reporting for long renders (a bar with ETA on a terminal, a plain line every ~10% otherwise) and the
// Ctrl-C protocol: the first SIGINT asks the render to stop after its current pass; a second one kills.
#pragma once

#include <atomic>
#include <chrono>
#include <string>

namespace snell::app {

/// Installs the SIGINT handler; returns the flag it sets. The handler restores the default action, so a second
/// Ctrl-C terminates immediately.
const std::atomic<bool>* install_interrupt_handler();

class Progress {
public:
    Progress(std::string label, bool quiet);
    /// fraction in [0, 1]; `detail` is appended (e.g. "12/64 spp").
    void update(double fraction, const std::string& detail);
    void finish(const std::string& summary);

private:
    std::string m_label;
    bool m_quiet, m_tty;
    int m_last_decile = -1;
    std::chrono::steady_clock::time_point m_start;
};

}  // namespace snell::app
