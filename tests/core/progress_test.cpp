#include "core/runtime/progress.h"

#include <string>

#include <gtest/gtest.h>

namespace pbrt {
namespace {

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

TEST(ProgressLine, ShowsDoneTotalRateElapsedAndEta) {
    const std::string line =
        formatProgressLine("Frames", 1040, 2304, 2.0, ProgressState::Running, 120);
    EXPECT_TRUE(contains(line, "Frames [")) << line;
    EXPECT_TRUE(contains(line, " 45% ")) << line;
    EXPECT_TRUE(contains(line, "1040/2304")) << line;
    EXPECT_TRUE(contains(line, "520/s")) << line;
    EXPECT_TRUE(contains(line, "2.0s ETA 2.4s")) << line;  // (2304 - 1040) / 520
}

TEST(ProgressLine, FinishedAndStoppedSayWhichAndWhere) {
    const std::string done =
        formatProgressLine("Frames", 2304, 2304, 4.5, ProgressState::Finished, 120);
    EXPECT_TRUE(contains(done, "100% 2304/2304")) << done;
    EXPECT_TRUE(contains(done, "took 4.5s")) << done;
    // A stop (Ctrl-C) shows where it stopped, not 100%.
    const std::string stopped =
        formatProgressLine("Frames", 1040, 2304, 2.0, ProgressState::Stopped, 120);
    EXPECT_TRUE(contains(stopped, " 45% 1040/2304")) << stopped;
    EXPECT_TRUE(contains(stopped, "stopped after 2.0s")) << stopped;
    EXPECT_FALSE(contains(stopped, "100%")) << stopped;
    EXPECT_FALSE(contains(stopped, "ETA")) << stopped;
}

TEST(ProgressLine, FitsEveryTerminalWidth) {
    for (int columns = 1; columns <= 300; ++columns)
        for (ProgressState state :
             {ProgressState::Running, ProgressState::Finished, ProgressState::Stopped}) {
            const std::string line =
                formatProgressLine("Rendering", 123456789, 987654321, 98765.4, state, columns);
            EXPECT_LE(static_cast<int>(line.size()), std::max(columns - 1, 1)) << columns;
            EXPECT_FALSE(line.empty());
        }
    // Wide terminals get the bar; narrow ones keep the numbers.
    EXPECT_TRUE(contains(formatProgressLine("Frames", 5, 10, 1, ProgressState::Running, 100), "["));
    const std::string narrow = formatProgressLine("Frames", 5, 10, 1, ProgressState::Running, 32);
    EXPECT_FALSE(contains(narrow, "[")) << narrow;
    EXPECT_TRUE(contains(narrow, "5/10")) << narrow;
}

TEST(ProgressLine, DurationsAndEdgeCases) {
    EXPECT_EQ(formatProgressDuration(12.34), "12.3s");
    EXPECT_EQ(formatProgressDuration(61), "1:01");
    EXPECT_EQ(formatProgressDuration(3725), "1:02:05");
    EXPECT_EQ(formatProgressDuration(-1), "0.0s");
    // Nothing done yet: no rate, an unknown ETA, no division by zero.
    const std::string start = formatProgressLine("Frames", 0, 10, 0, ProgressState::Running, 80);
    EXPECT_TRUE(contains(start, "0/10")) << start;
    EXPECT_TRUE(contains(start, "ETA ?")) << start;
    // More done than the total is shown as the total.
    EXPECT_TRUE(contains(formatProgressLine("F", 12, 10, 1, ProgressState::Running, 80), "10/10"));
}

}  // namespace
}  // namespace pbrt
