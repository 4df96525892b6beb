// The tools' one command-line layer (apps/common/command_line.h): the parser on
// its own, and every tool's --help against what the tool accepts -- one table
// drives both, so every option --help lists is accepted, --opt=value works as
// --opt value, an unknown option is refused (exit 2) and --version answers.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/command_line.h"
#include "thorlx/error.h"

using thorlx::cli::CommandLine;

namespace {

struct Parsed {
    std::string out;
    std::vector<std::string> dirs, files;
    double number = 0;
    bool flag = false;
};

CommandLine table(Parsed& p) {
    CommandLine cl("thorlx-example", "An example.");
    cl.usage("FILE ... --out DIR")
        .positional("FILE", "input files", [&](const std::string& v) { p.files.push_back(v); })
        .option("--out", "DIR", "output folder", [&](const std::string& v) { p.out = v; })
        .list("--dirs", "DIR", "folders", [&](const std::string& v) { p.dirs.push_back(v); })
        .option("--number", "X", "a number in [0, 10] (default 0)",
                [&](const std::string& v) { p.number = thorlx::cli::numberOption("--number", v, 0, 10); })
        .flag("--flag", "a switch", [&] { p.flag = true; });
    return cl;
}

std::string errorOf(const CommandLine& cl, std::vector<const char*> argv) {
    argv.insert(argv.begin(), "thorlx-example");
    try {
        cl.parse(int(argv.size()), argv.data());
    } catch (const thorlx::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CommandLine, ParsesBothSpellingsListsFlagsAndPositionals) {
    Parsed p;
    const CommandLine cl = table(p);
    const char* argv[] = {"x", "a.json", "--out=o1", "--dirs", "d1", "d2", "--number", "-0", "--flag", "b.json", "--dirs=d3"};
    ASSERT_TRUE(cl.parse(11, argv));
    EXPECT_EQ(p.out, "o1");
    EXPECT_EQ(p.dirs, (std::vector<std::string>{"d1", "d2", "d3"}));  // a list runs to the next option
    EXPECT_EQ(p.files, (std::vector<std::string>{"a.json", "b.json"}));
    EXPECT_TRUE(p.flag);
    Parsed q;
    const CommandLine c2 = table(q);
    const char* argv2[] = {"x", "--out", "o2", "--number=7.5"};
    ASSERT_TRUE(c2.parse(4, argv2));
    EXPECT_EQ(q.out, "o2");
    EXPECT_EQ(q.number, 7.5);
}

TEST(CommandLine, UsageErrorsNameTheOption) {
    Parsed p;
    const CommandLine cl = table(p);
    EXPECT_NE(errorOf(cl, {"--outt", "x"}).find("unknown option --outt"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"-o"}).find("unknown option -o"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"--out"}).find("option --out needs a value (DIR)"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"--dirs", "--flag"}).find("option --dirs needs at least one value"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"--flag=yes"}).find("option --flag takes no value"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"--number", "11"}).find("option --number: 11 is outside [0"), std::string::npos);
    EXPECT_NE(errorOf(cl, {"--number", "ten"}).find("option --number: expected a number, got 'ten'"), std::string::npos);
    const std::string h = cl.help();
    for (const std::string& o : cl.optionNames()) EXPECT_NE(h.find("  " + o), std::string::npos) << o << "\n" << h;
    EXPECT_NE(h.find("exit status: 0 done, 1"), std::string::npos);
    EXPECT_NE(cl.version().find("thorlx-example (libthorlx "), std::string::npos);
}

namespace {

struct ToolRun {
    int status;
    std::string out, err;
};

std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

ToolRun runTool(const std::string& exe, const std::string& args) {
    const std::string dir = ::testing::TempDir();
    const std::string o = dir + "/cli_out.txt", e = dir + "/cli_err.txt";
    const int rc = std::system(("'" + exe + "' " + args + " >'" + o + "' 2>'" + e + "'").c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
}

// The options a --help lists: words "--name" at the start of an option row.
std::set<std::string> listedOptions(const std::string& help) {
    std::set<std::string> out;
    const std::regex row(R"(^  (--[a-z0-9-]+))");
    std::istringstream in(help);
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_search(line, m, row)) out.insert(m[1]);
    }
    return out;
}

}  // namespace

TEST(ToolCommandLines, EveryToolAcceptsWhatItsHelpListsAndNothingElse) {
    const std::vector<std::string> tools = {THORLX_SIM_EXE,       THORLX_SYNTH_EXE,    THORLX_COMPARE_EXE,
                                            THORLX_CALIBRATE_EXE, THORLX_DIAGNOSE_EXE, THORLX_MONITOR_EXE};
    for (const std::string& exe : tools) {
        SCOPED_TRACE(exe);
        const ToolRun help = runTool(exe, "--help");
        ASSERT_EQ(help.status, 0) << help.err;
        const std::set<std::string> listed = listedOptions(help.out);
        EXPECT_GE(listed.size(), 5u) << help.out;
        EXPECT_TRUE(listed.count("--version") && listed.count("--help")) << help.out;
        for (const std::string& o : listed) {
            if (o == "--help" || o == "--version") continue;
            // The option followed by --help: a value it reads is "1"; a flag then prints the help.
            // Whatever the option makes of "1", it must not be unknown.
            const ToolRun r = runTool(exe, o + "=1 --help");
            const ToolRun f = runTool(exe, o + " --help");
            EXPECT_EQ(r.err.find("unknown option"), std::string::npos) << o << ": " << r.err;
            EXPECT_EQ(f.err.find("unknown option"), std::string::npos) << o << ": " << f.err;
        }
        const ToolRun bogus = runTool(exe, "--no-such-option");
        EXPECT_EQ(bogus.status, 2);
        EXPECT_NE(bogus.err.find("unknown option --no-such-option"), std::string::npos) << bogus.err;
        const ToolRun version = runTool(exe, "--version");
        EXPECT_EQ(version.status, 0);
        EXPECT_NE(version.out.find("(libthorlx "), std::string::npos) << version.out;
    }
}

// thorlx-sim --certification (docs/validation.md): the corridors, their probabilities and
// certification.json; an uncertainty without the mode, and a SCENARIO with it, refused.
TEST(ToolCommandLines, SimCertificationWritesTheCorridorsAndTheirProbabilities) {
    const std::string dir = ::testing::TempDir() + "/cert_" + std::to_string(::getpid());
    const std::string cal = ::testing::TempDir() + "/cert_cal_" + std::to_string(::getpid()) + ".json";
    { std::ofstream(cal) << R"({"params": {"tibia_compliance_spring.K0": {"stderr": 100000}}})"; }
    const ToolRun r = runTool(THORLX_SIM_EXE, "--certification --uncertainty '" + cal + "' --uncertainty-samples 8 --out '" + dir + "' --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("peak lower tibia compression, ball-of-foot impact"), std::string::npos) << r.out;
    const std::string j = slurp(dir + "/certification.json");
    EXPECT_NE(j.find("\"probability_linearized\""), std::string::npos);
    EXPECT_NE(j.find("\"samples\": 8"), std::string::npos) << j;
    EXPECT_EQ(runTool(THORLX_SIM_EXE, "ball1 --out '" + dir + "2' --uncertainty model").status, 2);
    const ToolRun both = runTool(THORLX_SIM_EXE, "ball1 --certification --out '" + dir + "3'");
    EXPECT_EQ(both.status, 2);
    EXPECT_NE(both.err.find("give no SCENARIO"), std::string::npos) << both.err;
    std::filesystem::remove_all(dir);
    std::remove(cal.c_str());
}
