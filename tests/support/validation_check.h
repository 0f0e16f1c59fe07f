// The validation check of every Vulkan test binary (issue 12 item 2): after the last test, once every context the
// binary made is destroyed (so the layer's object-leak reports at vkDestroyDevice and vkDestroyInstance are in),
// the process-wide validation log (gpu::ValidationLog::process()) must hold no message but those a negative
// control produced on purpose and excused. Compiled into each Vulkan test binary (tests/CMakeLists.txt), whose
// ctest entries run one test per process, so a message fails the test that caused it.
#pragma once

#include <cstddef>
#include <functional>

namespace snell::test {

/// Runs `release` before the final check: a binary-wide shared context (the parity tests') is destroyed there.
void before_validation_check(std::function<void()> release);

/// A negative control that produced `count` validation messages on purpose (and asserted what they say).
void excuse_validation_messages(size_t count);

}  // namespace snell::test
