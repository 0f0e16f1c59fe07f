// The final validation check of a Vulkan test binary (validation_check.h): a gtest environment whose TearDown runs
// after every test, releases the shared contexts, then fails on any message nobody excused.
#include "tests/support/validation_check.h"

#include "gpu/vk_context.h"

#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell::test {

namespace {

struct CheckState {
    std::vector<std::function<void()>> releases;
    size_t excused = 0;
};

CheckState& state() {
    static CheckState s;
    return s;
}

class ValidationCheck : public ::testing::Environment {
public:
    void TearDown() override {
        // Shared contexts first (their destruction is where leaked objects are reported), newest first.
        auto& releases = state().releases;
        for (auto it = releases.rbegin(); it != releases.rend(); ++it) (*it)();
        releases.clear();
        std::vector<std::string> messages = gpu::ValidationLog::process().messages();
        const size_t excused = state().excused;
        EXPECT_EQ(messages.size(), excused)
            << "Vulkan validation messages over this run (" << excused << " produced on purpose by negative controls)";
        // The first few, to say what went wrong (the negative controls' own come in their test's order, so
        // with a failure every message is shown: which one is unexpected is then plain).
        if (messages.size() != excused)
            for (size_t i = 0; i < messages.size() && i < 8; ++i) ADD_FAILURE() << "Vulkan validation: " << messages[i];
    }
};

[[maybe_unused]] ::testing::Environment* const k_environment = ::testing::AddGlobalTestEnvironment(new ValidationCheck);

}  // namespace

void before_validation_check(std::function<void()> release) { state().releases.push_back(std::move(release)); }

void excuse_validation_messages(size_t count) { state().excused += count; }

}  // namespace snell::test
