// A test whose prerequisite is missing (../shared/scenes, a GL context, ...) is skipped where the
// machine lacks it, and fails where PBRT_REQUIRE_ALL is set: CI and the project's own machines,
// on which scripts/install-deps.sh installs every prerequisite, so that no regression can hide as
// a skip there. The Python and shell tests follow the same switch (tests/cli/prerequisites.py,
// tests/cluster/test_slurm.sh, scripts/fuzz.sh).
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace pbrt {
namespace testing {

inline bool everyPrerequisiteRequired() {
    const char* value = std::getenv("PBRT_REQUIRE_ALL");
    return value && *value && std::string(value) != "0";
}

}  // namespace testing
}  // namespace pbrt

// PBRT_SKIP_OR_FAIL(why << ...): returns from the test (or SetUp) either way.
#define PBRT_SKIP_OR_FAIL(streamed_reason)                                                 \
    do {                                                                                   \
        std::ostringstream pbrt_skip_reason_;                                              \
        pbrt_skip_reason_ << streamed_reason;                                              \
        if (::pbrt::testing::everyPrerequisiteRequired())                                  \
            GTEST_FAIL() << pbrt_skip_reason_.str()                                        \
                         << " (PBRT_REQUIRE_ALL is set, so a missing prerequisite fails)"; \
        else                                                                               \
            GTEST_SKIP() << pbrt_skip_reason_.str()                                        \
                         << " (skipped; PBRT_REQUIRE_ALL=1 makes this a failure)";         \
    } while (0)
