#include "quadface/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <signal.h>

namespace quadface {

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "flag must be async-signal-safe");

extern "C" void on_interrupt(int) { g_interrupted.store(true, std::memory_order_relaxed); }

} // namespace

void install_interrupt_handler() {
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: the second Ctrl-C gets the default action, so a stuck job can still be killed.
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool interrupt_requested() noexcept { return g_interrupted.load(std::memory_order_relaxed); }

void throw_if_interrupted() {
    if (interrupt_requested()) {
        throw Interrupted();
    }
}

void set_interrupt_requested(bool value) noexcept { g_interrupted.store(value); }

} // namespace quadface
