// core/atomic_file.hpp: the one writer of attitude's output files.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
    EXPECT_EQ(r.error().message,
              p.string() + ": there is no folder " + (dir_ / "missing-folder").string());
    EXPECT_FALSE(fs::exists(p));
}

// Only a new name or a regular file is written; whatever else is at the path
// is someone else's and stays as it was (the tests run as root, where
// nothing else would stop a rename over a device).
TEST_F(AtomicFile, RefusesLinksFoldersDevicesAndFifosAndLeavesThemAlone) {
    const fs::path target = dir_ / "target.png", link = dir_ / "link.png",
                   folder = dir_ / "folder.png", fifo = dir_ / "fifo.png",
                   device = dir_ / "null.png";
    { std::ofstream(target) << "keep me"; }
    fs::create_symlink(target, link);
    fs::create_directory(folder);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const bool made_device =
        ::mknod(device.c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0;  // as /dev/null
    struct Case {
        fs::path path;
        std::string what;
    };
    std::vector<Case> cases = {{link, "is a symbolic link (to " + target.string() + ")"},
                               {folder, "is a folder"},
                               {fifo, "is a FIFO"},
                               {"/dev/null", "is a device"}};
    if (made_device) cases.push_back({device, "is a device"});
    for (const Case& c : cases) {
        auto r = write_file_atomically(c.path.string(), std::string_view("new"));
        ASSERT_FALSE(r) << c.path;
        EXPECT_EQ(r.error().message.rfind(c.path.string() + ": " + c.what, 0), 0u)
            << r.error().message;
        EXPECT_NE(r.error().message.find("left it untouched"), std::string::npos)
            << r.error().message;
        EXPECT_FALSE(fs::exists(temporary_of(c.path)));
    }
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(read(target), "keep me");
    EXPECT_TRUE(fs::is_directory(folder) && fs::is_empty(folder));
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    if (made_device) {
        EXPECT_TRUE(fs::is_character_file(device));
    }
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
