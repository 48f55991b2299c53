// runChildProcess: exit codes, signals, a missing program, the log file and
// captured output, standard input, the environment, the working directory,
// the timeout and the stop request (both kill the program and its process
// group, even when it ignores SIGTERM), no zombie left, and bad options
// refused with a message.
#include "flexfold/util/ChildProcess.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

namespace {

using flexfold::ChildProcessOptions;
using flexfold::ChildProcessResult;
using flexfold::runChildProcess;
using Ending = flexfold::ChildProcessResult::Ending;
using testing::HasSubstr;

const flexfold::test::ScratchDir scratch("flexfold-child-process-");

ChildProcessOptions shell(const std::string& script) {
    ChildProcessOptions o;
    o.program = "sh";
    o.arguments = {"-c", script};
    o.captureOutput = true;
    return o;
}

/** True when no child of this process is left, not even a zombie. */
bool noChildLeft() {
    errno = 0;
    return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD;
}

/** True once process pid is gone or a zombie (killed, waiting for its
 * parent), within a few seconds. */
bool processEnds(pid_t pid) {
    for (int i = 0; i < 400; ++i) {
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string line;
        if (!std::getline(stat, line)) return true;
        const auto close = line.rfind(')');
        if (close != std::string::npos && line.size() > close + 2 && line[close + 2] == 'Z')
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

std::string messageOf(const ChildProcessOptions& o) {
    try {
        runChildProcess(o);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no exception)";
}

TEST(ChildProcess, ExitCodesAreReported) {
    ChildProcessOptions ok;
    ok.program = "true";
    const ChildProcessResult r0 = runChildProcess(ok);
    EXPECT_EQ(r0.ending, Ending::Exited);
    EXPECT_EQ(r0.exitCode, 0);
    EXPECT_TRUE(r0.succeeded());

    const ChildProcessResult r3 = runChildProcess(shell("exit 3"));
    EXPECT_EQ(r3.ending, Ending::Exited);
    EXPECT_EQ(r3.exitCode, 3);
    EXPECT_FALSE(r3.succeeded());
    EXPECT_EQ(r3.message, "sh -c 'exit 3': exited with code 3");

    const ChildProcessResult killed = runChildProcess(shell("kill -9 $$"));
    EXPECT_EQ(killed.ending, Ending::KilledBySignal);
    EXPECT_EQ(killed.signal, SIGKILL);
    EXPECT_THAT(killed.message, HasSubstr("killed by signal 9"));
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, AMissingProgramIsReported) {
    ChildProcessOptions o;
    o.program = "flexfold-no-such-program";
    o.arguments = {"--version"};
    const ChildProcessResult onPath = runChildProcess(o);
    EXPECT_EQ(onPath.ending, Ending::NotStarted);
    EXPECT_EQ(onPath.errorNumber, ENOENT);
    EXPECT_EQ(onPath.message, "flexfold-no-such-program --version: not found on PATH");

    o.program = "/nonexistent/flexfold-tool";
    const ChildProcessResult byPath = runChildProcess(o);
    EXPECT_EQ(byPath.ending, Ending::NotStarted);
    EXPECT_EQ(byPath.errorNumber, ENOENT);
    EXPECT_THAT(byPath.message,
                HasSubstr("/nonexistent/flexfold-tool --version: cannot be started"));
    EXPECT_THAT(byPath.message, HasSubstr("No such file or directory"));

    EXPECT_EQ(flexfold::findProgram("flexfold-no-such-program"), "");
    EXPECT_EQ(flexfold::findProgram("/nonexistent/flexfold-tool"), "");
    EXPECT_EQ(flexfold::findProgram("/bin/sh"), "/bin/sh");
    EXPECT_THAT(flexfold::findProgram("sh"), testing::EndsWith("/sh"));
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, OutputGoesToTheLogFileOrIsCaptured) {
    const std::string dir = scratch.freshDir("log");
    ChildProcessOptions o = shell("echo out; echo err >&2; echo out again");
    o.captureOutput = false;
    o.logFile = dir + "/run.log";
    EXPECT_TRUE(runChildProcess(o).succeeded());
    EXPECT_EQ(flexfold::test::readAll(o.logFile), "out\nerr\nout again\n");
    // A second run truncates the log.
    o.arguments = {"-c", "echo second"};
    EXPECT_TRUE(runChildProcess(o).succeeded());
    EXPECT_EQ(flexfold::test::readAll(o.logFile), "second\n");

    const ChildProcessResult captured = runChildProcess(shell("echo out; echo err >&2"));
    EXPECT_EQ(captured.output, "out\nerr\n");

    ChildProcessOptions noLog = shell("true");
    noLog.captureOutput = false;
    noLog.logFile = dir + "/missing-folder/run.log";
    const ChildProcessResult r = runChildProcess(noLog);
    EXPECT_EQ(r.ending, Ending::NotStarted);
    EXPECT_THAT(r.message, HasSubstr("cannot open its log file '" + noLog.logFile + "'"));
}

TEST(ChildProcess, StandardInputIsATextAFileOrEmpty) {
    ChildProcessOptions o;
    o.program = "cat";
    o.captureOutput = true;
    EXPECT_EQ(runChildProcess(o).output, "");  // /dev/null: cat ends at once
    o.stdinText = std::string("line one\nline two\n") + std::string(200000, 'x');
    const ChildProcessResult fromText = runChildProcess(o);
    EXPECT_TRUE(fromText.succeeded()) << fromText.message;
    EXPECT_EQ(fromText.output, *o.stdinText);

    const std::string dir = scratch.freshDir("stdin");
    {
        std::ofstream f(dir + "/input.txt");
        f << "from a file\n";
    }
    o.stdinText.reset();
    o.stdinFile = dir + "/input.txt";
    EXPECT_EQ(runChildProcess(o).output, "from a file\n");
    o.stdinFile = dir + "/missing.txt";
    const ChildProcessResult missing = runChildProcess(o);
    EXPECT_EQ(missing.ending, Ending::NotStarted);
    EXPECT_THAT(missing.message, HasSubstr("cannot open its standard input '" + o.stdinFile));
}

TEST(ChildProcess, EnvironmentEntriesAreSetOnTopOfTheCallers) {
    ChildProcessOptions o = shell("echo \"$FLEXFOLD_CHILD_TEST $HOME_SEEN\"");
    ::setenv("HOME_SEEN", "inherited", 1);
    o.environment = {"FLEXFOLD_CHILD_TEST=42"};
    EXPECT_EQ(runChildProcess(o).output, "42 inherited\n");
    o.environment = {"HOME_SEEN=replaced"};
    EXPECT_EQ(runChildProcess(o).output, " replaced\n");
    ::unsetenv("HOME_SEEN");
}

TEST(ChildProcess, WorkingDirectoryIsHonoured) {
    const std::string dir = scratch.freshDir("cwd");
    ChildProcessOptions o = shell("pwd; echo made > here.txt");
    o.workingDirectory = dir;
    const ChildProcessResult r = runChildProcess(o);
    EXPECT_TRUE(r.succeeded()) << r.message;
    EXPECT_EQ(r.output, std::filesystem::canonical(dir).string() + "\n");
    EXPECT_TRUE(std::filesystem::exists(dir + "/here.txt"));

    o.workingDirectory = dir + "/missing";
    const ChildProcessResult missing = runChildProcess(o);
    EXPECT_EQ(missing.ending, Ending::NotStarted);
    EXPECT_THAT(missing.message,
                HasSubstr("cannot run in the working directory '" + o.workingDirectory + "'"));
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, TimeoutKillsASleepAndItsProcessGroup) {
    const std::string dir = scratch.freshDir("timeout");
    // The shell starts a second sleep in the background: the kill reaches it
    // too (the program's own process group).
    ChildProcessOptions o = shell("sleep 10 & echo $! > inner.pid; sleep 10");
    o.workingDirectory = dir;
    o.timeout_s = 0.3;
    const ChildProcessResult r = runChildProcess(o);
    EXPECT_EQ(r.ending, Ending::TimedOut);
    EXPECT_THAT(r.message, HasSubstr("exceeded the timeout of 0.3 s and was killed"));
    EXPECT_THAT(r.message, HasSubstr("sh -c"));
    EXPECT_LT(r.wallTime_s, 10);
    EXPECT_TRUE(noChildLeft());
    const pid_t inner = std::stoi(flexfold::test::readAll(dir + "/inner.pid"));
    EXPECT_TRUE(processEnds(inner)) << "the background sleep " << inner << " survived";
}

// A program that ignores SIGTERM (sh's `trap "" TERM`, inherited by its
// sleeps) ends only by SIGKILL: the timeout and the stop request must reach
// it and its background child, and well before the sleeps would end.
TEST(ChildProcess, TimeoutAndStopKillAProgramThatIgnoresSigterm) {
    const std::string dir = scratch.freshDir("ignores-term");
    const std::string script = "trap '' TERM; sleep 20 & echo $! > inner.pid; sleep 20";
    ChildProcessOptions o = shell(script);
    o.workingDirectory = dir;
    o.timeout_s = 0.3;
    const ChildProcessResult timedOut = runChildProcess(o);
    EXPECT_EQ(timedOut.ending, Ending::TimedOut) << timedOut.message;
    EXPECT_THAT(timedOut.message, HasSubstr("exceeded the timeout of 0.3 s and was killed"));
    EXPECT_LT(timedOut.wallTime_s, 5);
    EXPECT_TRUE(noChildLeft());
    const pid_t inner = std::stoi(flexfold::test::readAll(dir + "/inner.pid"));
    EXPECT_TRUE(processEnds(inner)) << "the background sleep " << inner << " survived";

    volatile std::sig_atomic_t flag = 0;
    ChildProcessOptions s = shell(script);
    s.workingDirectory = dir;
    s.control.stopFlag = &flag;
    std::thread stopper([&flag] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        flag = SIGINT;
    });
    const ChildProcessResult stopped = runChildProcess(s);
    stopper.join();
    EXPECT_EQ(stopped.ending, Ending::Stopped) << stopped.message;
    EXPECT_THAT(stopped.message, HasSubstr("stopped (interrupted by SIGINT) and killed"));
    EXPECT_LT(stopped.wallTime_s, 5);
    EXPECT_TRUE(noChildLeft());
    const pid_t inner2 = std::stoi(flexfold::test::readAll(dir + "/inner.pid"));
    EXPECT_NE(inner2, inner);
    EXPECT_TRUE(processEnds(inner2)) << "the background sleep " << inner2 << " survived";
}

TEST(ChildProcess, StopRequestKillsASleep) {
    volatile std::sig_atomic_t flag = 0;
    ChildProcessOptions o;
    o.program = "sleep";
    o.arguments = {"10"};
    o.control.stopFlag = &flag;
    std::thread stopper([&flag] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        flag = SIGINT;
    });
    const ChildProcessResult r = runChildProcess(o);
    stopper.join();
    EXPECT_EQ(r.ending, Ending::Stopped);
    EXPECT_EQ(r.message, "sleep 10: stopped (interrupted by SIGINT) and killed");
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, NoZombieIsLeft) {
    for (const char* script : {"exit 0", "exit 7", "kill -TERM $$", "echo x >&2"})
        runChildProcess(shell(script));
    ChildProcessOptions missing;
    missing.program = "/nonexistent/flexfold-tool";
    runChildProcess(missing);
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, BadOptionsAreRefusedWithAMessage) {
    ChildProcessOptions o;
    EXPECT_THAT(messageOf(o), HasSubstr("the program is empty"));
    o.program = "true";
    o.timeout_s = -1;
    EXPECT_THAT(messageOf(o), HasSubstr("timeout -1 s is not allowed (>= 0; 0 = no limit)"));
    o.timeout_s = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THAT(messageOf(o), HasSubstr("timeout nan s is not allowed"));
    o.timeout_s = 0;
    o.stdinFile = "in.txt";
    o.stdinText = "text";
    EXPECT_THAT(messageOf(o), HasSubstr("both a standard input file ('in.txt')"));
    o.stdinText.reset();
    o.logFile = "run.log";
    o.captureOutput = true;
    EXPECT_THAT(messageOf(o), HasSubstr("both a log file ('run.log') and captureOutput"));
    o.captureOutput = false;
    o.environment = {"=x"};
    EXPECT_THAT(messageOf(o), HasSubstr("environment entry '=x' is not NAME=value"));
    EXPECT_TRUE(noChildLeft());
}

TEST(ChildProcess, CommandLinesAreQuotedForMessages) {
    EXPECT_EQ(flexfold::formatCommandLine("ffmpeg", {"-i", "a b.png", "it's", ""}),
              "ffmpeg -i 'a b.png' 'it'\\''s' ''");
}

}  // namespace
