// core/atomic_file.hpp: the one writer of attitude's output files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/atomic_file.hpp"

namespace attitude {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class AtomicFile : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("attitude-atomic-" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string temporary_of(const fs::path& p) const {
        return p.string() + ".tmp-" + std::to_string(::getpid());
    }
    fs::path dir_;
};

TEST_F(AtomicFile, WritesTheWholeTextAndLeavesNoTemporary) {
    const fs::path p = dir_ / "a.json";
    ASSERT_TRUE(write_file_atomically(p.string(), std::string_view("{\"x\": 1}\n")));
    EXPECT_EQ(read(p), "{\"x\": 1}\n");
    EXPECT_FALSE(fs::exists(temporary_of(p)));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(AtomicFile, ReplacesAnEarlierFileWhole) {
    const fs::path p = dir_ / "b.txt";
    ASSERT_TRUE(write_file_atomically(p.string(), std::string(100000, 'x')));
    ASSERT_TRUE(write_file_atomically(p.string(), std::string_view("short")));
    EXPECT_EQ(read(p), "short");
}

TEST_F(AtomicFile, AFailedWriteNamesThePathAndLeavesNothing) {
    const fs::path p = dir_ / "missing-folder" / "c.png";
    auto r = write_file_atomically(p.string(), std::string_view("data"));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, p.string() + ": cannot write (No such file or directory)");
    EXPECT_FALSE(fs::exists(p));
}

TEST_F(AtomicFile, AStaleTemporaryIsReplacedNotFollowed) {
    const fs::path p = dir_ / "d.txt", victim = dir_ / "victim.txt";
    { std::ofstream(victim) << "keep me"; }
    // A symbolic link where the temporary goes: it must not be written through.
    fs::create_symlink(victim, temporary_of(p));
    ASSERT_TRUE(write_file_atomically(p.string(), std::string_view("new")));
    EXPECT_EQ(read(p), "new");
    EXPECT_EQ(read(victim), "keep me");
    EXPECT_FALSE(fs::is_symlink(p));
}

TEST_F(AtomicFile, BytesAreWrittenAsTheyAre) {
    const fs::path p = dir_ / "e.bin";
    const std::uint8_t bytes[] = {0x89, 'P', 'N', 'G', 0, 0xff, '\n'};
    ASSERT_TRUE(write_file_atomically(p.string(), bytes));
    EXPECT_EQ(read(p), std::string(reinterpret_cast<const char*>(bytes), sizeof bytes));
}

}  // namespace
}  // namespace attitude
