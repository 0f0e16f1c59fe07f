// Terminal progress bar / plain progress lines, and the SIGINT flag.
#include "app/progress.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace snell::app {

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
    g_interrupted.store(true);
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C kills the process
}

std::string format_seconds(double s) {
    char buf[64];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
    else std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(s) % 60);
    return buf;
}

}  // namespace

const std::atomic<bool>* install_interrupt_handler() {
    g_interrupted.store(false);
    std::signal(SIGINT, on_sigint);
    return &g_interrupted;
}

Progress::Progress(std::string label, bool quiet)
    : m_label(std::move(label)), m_quiet(quiet), m_tty(::isatty(STDERR_FILENO) != 0),
      m_start(std::chrono::steady_clock::now()) {}

void Progress::update(double fraction, const std::string& detail) {
    if (m_quiet) return;
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    if (m_tty) {
        const int width = 30;
        int filled = int(std::lround(fraction * width));
        std::string bar(size_t(filled), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\r%s [%s] %5.1f%% %s  elapsed %s  eta %s   ", m_label.c_str(), bar.c_str(),
                     100 * fraction, detail.c_str(), format_seconds(elapsed).c_str(), format_seconds(eta).c_str());
        std::fflush(stderr);
    } else {
        int decile = int(std::floor(fraction * 10 + 1e-9));
        if (decile == m_last_decile) return;
        m_last_decile = decile;
        std::fprintf(stderr, "%s: %3.0f%% %s, elapsed %s, eta %s\n", m_label.c_str(), 100 * fraction, detail.c_str(),
                     format_seconds(elapsed).c_str(), format_seconds(eta).c_str());
    }
}

void Progress::finish(const std::string& summary) {
    if (m_quiet) return;
    if (m_tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "%s: %s\n", m_label.c_str(), summary.c_str());
}

}  // namespace snell::app
