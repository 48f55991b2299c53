// writeFileAtomically under environment faults: a full filesystem (a 300 kB
// tmpfs, or /dev/full's ENOSPC where mounting is not allowed) and a
// read-only folder. A failed write names the system's reason, removes its
// temporary file and leaves an earlier file of that name untouched.
#include "flexfold/util/AtomicWrite.h"
#include "support/ScratchMount.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

using flexfold::writeFileAtomically;
using testing::HasSubstr;

TEST(AtomicWrite, WritesAndReplaces) {
    const std::string dir = flexfold::test::tempPath("atomic");
    std::filesystem::create_directories(dir);
    writeFileAtomically(dir + "/a.txt", "one");
    writeFileAtomically(dir + "/a.txt", "two");
    EXPECT_EQ(flexfold::test::readAll(dir + "/a.txt"), "two");
    EXPECT_TRUE(flexfold::test::temporaryFilesIn(dir).empty());
    std::filesystem::remove_all(dir);
}

TEST(AtomicWrite, FullFilesystemKeepsTheEarlierFileAndNoTemporary) {
    flexfold::test::ScratchMount m(flexfold::test::tempPath("full"), 300);
    if (!m.mounted)
        GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN); "
                        "AtomicWrite.DeviceFullIsReported covers ENOSPC";
    writeFileAtomically(m.dir + "/summary.json", "earlier\n");
    const std::string big(1 << 20, 'x');  // 1 MiB into 300 kB
    try {
        writeFileAtomically(m.dir + "/summary.json", big);
        ADD_FAILURE() << "a 1 MiB write into a 300 kB filesystem succeeded";
    } catch (const std::runtime_error& e) {
        EXPECT_THAT(e.what(), HasSubstr("No space left on device"));
        EXPECT_THAT(e.what(), HasSubstr("summary.json"));
    }
    EXPECT_EQ(flexfold::test::readAll(m.dir + "/summary.json"), "earlier\n");
    EXPECT_THAT(flexfold::test::temporaryFilesIn(m.dir), testing::IsEmpty());
}

TEST(AtomicWrite, DeviceFullIsReported) {
    // Without a mount: /dev/full fails every write with ENOSPC. The next
    // temporary name of the write (path.tmp.<pid>.<serial>, the serial one
    // past the name taken here) is made a symlink to it.
    const std::string dir = flexfold::test::tempPath("devfull");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/out.csv";
    writeFileAtomically(path, "earlier\n");
    const std::string next = flexfold::temporaryNameFor(path);  // serial k; the write takes k + 1
    const auto dot = next.find_last_of('.');
    const std::string predicted =
        next.substr(0, dot + 1) + std::to_string(std::stoul(next.substr(dot + 1)) + 1);
    std::filesystem::create_symlink("/dev/full", predicted);
    try {
        writeFileAtomically(path, std::string(100000, 'y'));
        ADD_FAILURE() << "writing to /dev/full succeeded";
    } catch (const std::runtime_error& e) {
        EXPECT_THAT(e.what(), HasSubstr("No space left on device"));
    }
    EXPECT_EQ(flexfold::test::readAll(path), "earlier\n");
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(predicted)))
        << "the temporary name was left behind";
    std::filesystem::remove_all(dir);
}

TEST(AtomicWrite, ReadOnlyFolderIsReportedAndLeavesNothing) {
    flexfold::test::ScratchMount m(flexfold::test::tempPath("ro"), 300);
    writeFileAtomically(m.dir + "/a.txt", "earlier\n");
    bool readOnly = false;
    if (m.mounted) {
        readOnly = m.makeReadOnly();
    } else if (::geteuid() != 0) {
        readOnly = ::chmod(m.dir.c_str(), 0555) == 0;
    }
    if (!readOnly) GTEST_SKIP() << "cannot make a read-only folder here";
    try {
        writeFileAtomically(m.dir + "/a.txt", "new\n");
        ADD_FAILURE() << "writing into a read-only folder succeeded";
    } catch (const std::runtime_error& e) {
        EXPECT_THAT(e.what(), testing::AnyOf(HasSubstr("Read-only file system"),
                                             HasSubstr("Permission denied")));
        EXPECT_THAT(e.what(), HasSubstr("a.txt"));
    }
    EXPECT_EQ(flexfold::test::readAll(m.dir + "/a.txt"), "earlier\n");
    EXPECT_THAT(flexfold::test::temporaryFilesIn(m.dir), testing::IsEmpty());
    if (!m.mounted) ::chmod(m.dir.c_str(), 0755);
}
