// writeFileAtomically (core/image/image_io.h): the file appears complete under its name or not at
// all, replaces an existing one, leaves no temporary behind, and names the file when it fails.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/image/image_io.h"

namespace pbrt {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class AtomicWrite : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("pbrt-atomic-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    size_t entries() const {
        return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), {}));
    }
    fs::path dir_;
};

TEST_F(AtomicWrite, NewFileHasTheBytesAndNothingElseIsLeft) {
    const std::string bytes("vismap\0bytes", 12);
    writeFileAtomically((dir_ / "a.vismap").string(), bytes);
    EXPECT_EQ(slurp(dir_ / "a.vismap"), bytes);
    EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicWrite, ReplacesAnExistingFile) {
    writeFileAtomically((dir_ / "a.vismap").string(), std::string(5000, 'x'));
    writeFileAtomically((dir_ / "a.vismap").string(), "short");
    EXPECT_EQ(slurp(dir_ / "a.vismap"), "short");
    EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicWrite, RelativePathAndEmptyFile) {
    const fs::path cwd = fs::current_path();
    fs::current_path(dir_);
    writeFileAtomically("b.vismap", "");
    fs::current_path(cwd);
    EXPECT_TRUE(fs::exists(dir_ / "b.vismap"));
    EXPECT_EQ(fs::file_size(dir_ / "b.vismap"), 0u);
}

TEST_F(AtomicWrite, MissingDirectoryNamesTheFile) {
    const std::string path = (dir_ / "no" / "such" / "c.vismap").string();
    try {
        writeFileAtomically(path, "x");
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
    }
    EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicWrite, ADirectoryInTheWayIsAnErrorAndLeavesNothing) {
    fs::create_directories(dir_ / "d.vismap");
    EXPECT_THROW(writeFileAtomically((dir_ / "d.vismap").string(), "x"), std::runtime_error);
    EXPECT_EQ(entries(), 1u);  // only the directory
    EXPECT_TRUE(fs::is_directory(dir_ / "d.vismap"));
}

}  // namespace
}  // namespace pbrt
