// The tests' scratch folder (tests/support/ScratchDir.h): a new, empty
// folder however many there are and whatever an earlier run left behind,
// removed with everything in it when it goes.
#include "support/ScratchDir.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using flexfold::test::ScratchDir;

TEST(ScratchDir, EachIsANewEmptyFolderRemovedWithItsContents) {
    std::string first, second;
    {
        const ScratchDir a("flexfold-scratch-test-"), b("flexfold-scratch-test-");
        first = a.getPath();
        second = b.getPath();
        EXPECT_NE(first, second);
        for (const std::string& p : {first, second}) {
            EXPECT_TRUE(fs::is_directory(p)) << p;
            EXPECT_TRUE(fs::is_empty(p)) << p;
            EXPECT_EQ(fs::path(p).parent_path(), fs::temp_directory_path()) << p;
            EXPECT_EQ(fs::path(p).filename().string().rfind("flexfold-scratch-test-", 0), 0u) << p;
        }
        const std::string sub = a.freshDir("sub");
        std::ofstream(sub + "/file.txt") << "x";
        EXPECT_EQ(a.freshDir("sub"), sub);
        EXPECT_TRUE(fs::is_empty(sub)) << "freshDir did not empty " << sub;
        std::ofstream(sub + "/file.txt") << "x";
    }
    EXPECT_FALSE(fs::exists(first));
    EXPECT_FALSE(fs::exists(second));
}

// A process that was killed leaves its folder; a later process of the same
// pid (or this one) must not find its files there.
TEST(ScratchDir, WhatAnEarlierRunLeftIsNotReused) {
    const fs::path byPid = fs::temp_directory_path() /
                           ("flexfold-scratch-test-leftover-" + std::to_string(::getpid()));
    fs::create_directories(byPid);
    std::ofstream((byPid / "stale.txt").string()) << "from an earlier run";
    {
        const ScratchDir d("flexfold-scratch-test-leftover-");
        EXPECT_NE(fs::path(d.getPath()), byPid);
        EXPECT_TRUE(fs::is_empty(d.getPath()));
    }
    EXPECT_TRUE(fs::exists(byPid / "stale.txt")) << "another's folder was removed";
    fs::remove_all(byPid);
}

}  // namespace
