// plotWithGnuplot: a plot is written with its script kept next to it and no
// temporary left; a failing script writes no image and says why, naming the
// command and quoting gnuplot's own error.
#include "flexfold/util/ChildProcess.h"
#include "flexfold/util/Gnuplot.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const flexfold::test::ScratchDir scratch("flexfold-gnuplot-");

std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(Gnuplot, APlotIsWrittenWithItsScript) {
    FLEXFOLD_REQUIRE_TOOL(!flexfold::findProgram("gnuplot").empty(), "gnuplot is not on PATH");
    const std::string dir = scratch.freshDir("plot");
    const flexfold::PlotOutcome o =
        flexfold::plotWithGnuplot("plot sin(x) title 'it''s a sine'", dir + "/sine.png", 200, 150);
    ASSERT_TRUE(o.written) << o.message;
    EXPECT_THAT(o.message, HasSubstr("plot written to " + dir + "/sine.png"));
    EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"sine.gp", "sine.png"}));
    const std::string script = flexfold::test::readAll(dir + "/sine.gp");
    EXPECT_THAT(script, HasSubstr(" size 200,150\nset output '" + dir + "/sine.png'\n"));
}

TEST(Gnuplot, AFailingScriptWritesNoImageAndSaysWhy) {
    FLEXFOLD_REQUIRE_TOOL(!flexfold::findProgram("gnuplot").empty(), "gnuplot is not on PATH");
    const std::string dir = scratch.freshDir("bad");
    const flexfold::PlotOutcome o = flexfold::plotWithGnuplot("plot sin(x", dir + "/bad.png");
    EXPECT_FALSE(o.written);
    EXPECT_THAT(o.message, HasSubstr("gnuplot failed: "));
    EXPECT_THAT(o.message, HasSubstr("exited with code 1"));
    EXPECT_THAT(o.message, HasSubstr("')' expected"));  // gnuplot's own words
    EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"bad.gp"}));
}

}  // namespace
