// Capabilities are a type with one spelling each (core/plugin/capability.h).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/plugin/capability.h"

namespace pbrt {
namespace {

TEST(Capability, EveryCapabilityHasOneDistinctNameThatParsesBack) {
    std::set<std::string> names;
    for (int k = 0; k <= static_cast<int>(Capability::TestSpecial); ++k) {
        const Capability c = static_cast<Capability>(k);
        const std::string name = capabilityName(c);
        EXPECT_NE(name, "?") << k;
        EXPECT_TRUE(names.insert(name).second) << name << " twice";
        EXPECT_EQ(parseCapability(name), c) << name;
    }
    EXPECT_EQ(std::string(capabilityName(Capability::HemicubeGlobal)), "hemicube-global");
    // A misspelling is no capability (in C++ it does not compile).
    EXPECT_FALSE(parseCapability("hemicube-globl").has_value());
    EXPECT_FALSE(parseCapability("").has_value());
}

}  // namespace
}  // namespace pbrt
