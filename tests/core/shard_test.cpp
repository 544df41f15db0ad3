// Sharding: the split covers every frame exactly once, whatever the counts; manifests round-trip
// and every malformed one is refused with its line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "core/pipeline/shard.h"

namespace pbrt {
namespace {

TEST(Shard, ParseAcceptsOnlyIOfN) {
    std::string why;
    auto s = parseShard("3/8", &why);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->index, 3);
    EXPECT_EQ(s->count, 8);
    for (const char* bad : {"", "3", "8/8", "9/8", "-1/4", "1/0", "a/4", "1/4x", "1//4", "/4"})
        EXPECT_FALSE(parseShard(bad, &why)) << bad;
}

TEST(Shard, RangesCoverEveryFrameOnceAndNearlyEqually) {
    for (int64_t begin : {0, 7}) {
        for (int64_t frames : {0, 1, 3, 4, 5, 100, 1001}) {
            for (int64_t n : {1, 2, 3, 4, 7, 64}) {
                std::vector<int> hits(static_cast<size_t>(frames), 0);
                int64_t previousEnd = begin, smallest = INT64_MAX, largest = 0;
                for (int64_t i = 0; i < n; ++i) {
                    int64_t b, e;
                    shardRange(begin, begin + frames, ShardSpec{i, n}, &b, &e);
                    EXPECT_EQ(b, previousEnd);  // contiguous, in order
                    previousEnd = e;
                    smallest = std::min(smallest, e - b);
                    largest = std::max(largest, e - b);
                    for (int64_t f = b; f < e; ++f) ++hits[static_cast<size_t>(f - begin)];
                }
                EXPECT_EQ(previousEnd, begin + frames);
                EXPECT_LE(largest - smallest, 1);
                for (int h : hits) EXPECT_EQ(h, 1);
            }
        }
    }
}

std::string temp(const std::string& name) {
    return ::testing::TempDir() + "/pbrt_shard_" + std::to_string(getpid()) + "_" + name;
}

TEST(Shard, ManifestRoundTripsWithHashesAndRelativePaths) {
    const std::string data = temp("a.vismap");
    {
        std::ofstream out(data, std::ios::binary);
        out << "some bytes";
    }
    std::optional<ManifestFile> f = describeFile(data);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->bytes, 10u);
    // FNV-1a 64 of "some bytes", computed independently.
    uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : std::string("some bytes")) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    EXPECT_EQ(f->hash, h);
    ShardManifest m;
    m.scenes = {"/abs/scene.pbrt"};
    m.shard = {2, 5};
    m.runBegin = 10;
    m.runEnd = 110;
    m.shardBegin = 50;
    m.shardEnd = 70;
    m.host = "node";
    m.started = utcTimestamp();
    m.seconds = 1.5;
    m.workingDirectory = "/work dir";
    m.commandLine = {"pbrt", "--shard", "2/5", "--manifest", "m.manifest", "scene.pbrt"};
    m.frames = {{50, "rendered", 0.25, {*f}},
                {51, "skipped", 0, {}},
                {52, "failed", 0, {}},
                {53, "interrupted", 0, {}}};
    const std::string path = temp("m.manifest");
    writeShardManifest(path, m);
    const ShardManifest r = readShardManifest(path);
    EXPECT_EQ(r.scenes, m.scenes);
    EXPECT_EQ(r.shard.index, 2);
    EXPECT_EQ(r.shard.count, 5);
    EXPECT_EQ(r.runBegin, 10);
    EXPECT_EQ(r.shardEnd, 70);
    ASSERT_EQ(r.frames.size(), 4u);
    EXPECT_EQ(r.frames[3].status, "interrupted");  // a signal stopped the shard first
    EXPECT_EQ(r.workingDirectory, "/work dir");
    EXPECT_EQ(r.commandLine, m.commandLine);
    EXPECT_EQ(r.frames[0].status, "rendered");
    ASSERT_EQ(r.frames[0].files.size(), 1u);
    // Recorded relative to the manifest's directory (both are in TempDir).
    EXPECT_EQ(r.frames[0].files[0].path, "pbrt_shard_" + std::to_string(getpid()) + "_a.vismap");
    EXPECT_EQ(r.frames[0].files[0].hash, h);
    EXPECT_EQ(r.frames[1].status, "skipped");
    std::remove(data.c_str());
    std::remove(path.c_str());
}

TEST(Shard, MalformedManifestsAreRefusedWithTheirLine) {
    const std::string head =
        "pbrt-shard-manifest\t1\nshard\t0\t2\nrun_frames\t0\t4\nshard_frames\t0\t2\n";
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"", "empty"},
        {"pbrt-shard-manifest\t2\n", ":1:"},
        {head, "truncated"},
        {head + "frame\t0\tdone\t0\nend\n", ":5:"},
        {head + "frame\t0\trendered\t0\ta.vismap\t10\tzz\nend\n", ":5:"},
        {head + "frame\tx\trendered\t0\nend\n", ":5:"},
        {head + "end\nmore\n", ":6:"},
        {"pbrt-shard-manifest\t1\nshard\t3\t2\nrun_frames\t0\t4\nshard_frames\t0\t2\nend\n", ":2:"},
        {"pbrt-shard-manifest\t1\nend\n", "missing"},
    };
    for (const auto& [text, expected] : bad) {
        const std::string path = temp("bad.manifest");
        {
            std::ofstream out(path);
            out << text;
        }
        try {
            readShardManifest(path);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
                << e.what() << " (wanted '" << expected << "')";
            EXPECT_NE(std::string(e.what()).find("bad.manifest"), std::string::npos);
        }
        std::remove(path.c_str());
    }
}

}  // namespace
}  // namespace pbrt
