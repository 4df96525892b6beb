// The output protocol as the tools keep it (issue 13, README "Exit status and
// outputs"): for each tool and each way a run can fail -- bad input, a failed
// integration (its work budget spent), a full disk (a file-size limit on the
// process, SIGXFSZ ignored so writes fail with EFBIG), a second writer holding
// the folder -- the output folder is byte for byte what it was before, nothing is
// left beside it, and the exit status says which kind of failure it was.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "folder_snapshot.h"

namespace fs = std::filesystem;
using thorlx::test::siblings;
using thorlx::test::snapshot;

namespace {

const std::string kSource = THORLX_SOURCE_DIR;

struct TempDir {
    fs::path path;
    TempDir() {
        char tmpl[] = "/tmp/thorlx-tool-outputs-XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~TempDir() { fs::remove_all(path); }
};

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}


struct ToolRun {
    int status;
    std::string err;
};

// Runs `command` (a shell command line) with an optional file-size limit in KiB.
ToolRun run(const fs::path& dir, const std::string& command, long file_size_kib = 0) {
    const fs::path err = dir / "stderr.txt";
    std::string line = "trap '' XFSZ; ";
    if (file_size_kib > 0) line += "ulimit -f " + std::to_string(file_size_kib) + "; ";
    line += command + " >/dev/null 2>'" + err.string() + "'";
    const int rc = std::system(("sh -c \"" + line + "\"").c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, readText(err)};
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A scenario the integration cannot finish: its step budget is far too small.
fs::path exhaustedScenario(const fs::path& dir) {
    std::ifstream in(kSource + "/data/scenarios/ball1.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j["model"] = kSource + "/models/thorlx_left.urdf";
    j["solver"]["max_steps"] = 10;
    const fs::path p = dir / "exhausted.json";
    std::ofstream(p) << j.dump(2);
    return p;
}

// The folder and what a user keeps in it; the failures must leave both exactly so.
struct Prepared {
    fs::path out;
    std::map<std::string, std::string> before;
};

Prepared prepared(const fs::path& dir, const std::string& name) {
    Prepared p{dir / name, {}};
    fs::create_directories(p.out / "mine");
    std::ofstream(p.out / "summary.json") << "{\"an earlier result\": true}\n";
    std::ofstream(p.out / "mine" / "notes.txt") << "the user's own\n";
    p.before = snapshot(p.out);
    return p;
}

void expectUntouched(const Prepared& p, const fs::path& parent, const std::string& what) {
    EXPECT_EQ(snapshot(p.out), p.before) << what << ": the output folder changed";
    for (const std::string& s : siblings(parent))
        EXPECT_TRUE(s.find(".staging-") == std::string::npos && s.find(".lock") == std::string::npos)
            << what << ": left behind " << s;
}

// A live second writer: a lock file naming this test's own process.
void holdLock(const Prepared& p) {
    std::ofstream(p.out.parent_path() / ("." + p.out.filename().string() + ".lock")) << ::getpid() << " other-run\n";
}
void releaseLock(const Prepared& p) { fs::remove(p.out.parent_path() / ("." + p.out.filename().string() + ".lock")); }

}  // namespace

TEST(ToolOutputs, ThorlxSimLeavesTheFolderAsItWasOnEveryFailure) {
    TempDir t;
    const std::string sim = q(THORLX_SIM_EXE), ball1 = q(kSource + "/data/scenarios/ball1.json");
    Prepared p = prepared(t.path, "out");
    ToolRun r = run(t.path, sim + " " + q(t.path / "no_such.json") + " --out " + q(p.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("no_such.json"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "bad input");

    r = run(t.path, sim + " " + q(exhaustedScenario(t.path)) + " --out " + q(p.out));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("work budget exceeded"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "failed integration");

    r = run(t.path, sim + " " + ball1 + " --out " + q(p.out) + " --quiet", 64);  // 64 KiB: the CSV does not fit
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "full disk");

    holdLock(p);
    r = run(t.path, sim + " " + ball1 + " --out " + q(p.out) + " --quiet");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("being written by another run"), std::string::npos) << r.err;
    releaseLock(p);
    expectUntouched(p, t.path, "second writer");

    // And when it succeeds: its files in, the user's kept, the earlier summary replaced.
    r = run(t.path, sim + " " + ball1 + " --out " + q(p.out) + " --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readText(p.out / "mine" / "notes.txt"), "the user's own\n");
    EXPECT_NE(readText(p.out / "summary.json").find("\"scenario\": \"ball1\""), std::string::npos);
    EXPECT_TRUE(fs::exists(p.out / "iso-mme"));
}

TEST(ToolOutputs, ThorlxSynthAndCompareLeaveTheFolderAsItWas) {
    TempDir t;
    const std::string heel1 = q(kSource + "/data/scenarios/heel1.json");
    Prepared p = prepared(t.path, "synth_out");
    ToolRun r = run(t.path, q(THORLX_SYNTH_EXE) + " " + heel1 + " --out " + q(p.out) + " --noise 2");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--noise"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "synth, bad option");
    r = run(t.path, q(THORLX_SYNTH_EXE) + " " + q(exhaustedScenario(t.path)) + " --out " + q(p.out));
    EXPECT_EQ(r.status, 1) << r.err;
    expectUntouched(p, t.path, "synth, failed integration");
    r = run(t.path, q(THORLX_SYNTH_EXE) + " " + heel1 + " --out " + q(p.out), 8);  // a channel file does not fit
    EXPECT_EQ(r.status, 1) << r.err;
    expectUntouched(p, t.path, "synth, full disk");

    // A measurement to compare with, then compare's failures.
    ASSERT_EQ(run(t.path, q(THORLX_SYNTH_EXE) + " " + heel1 + " --out " + q(t.path / "meas")).status, 0);
    Prepared c = prepared(t.path, "cmp_out");
    r = run(t.path, q(THORLX_COMPARE_EXE) + " --scenarios " + heel1 + " --measurements " + q(t.path / "nowhere") +
                        " --out " + q(c.out));
    EXPECT_EQ(r.status, 2) << r.err;
    expectUntouched(c, t.path, "compare, bad input");
    r = run(t.path, q(THORLX_COMPARE_EXE) + " --scenarios " + heel1 + " --measurements " + q(t.path / "meas") +
                        " --out " + q(c.out) + " --quiet", 256);  // the report does not fit
    EXPECT_NE(r.status, 0) << r.err;
    expectUntouched(c, t.path, "compare, full disk");
    holdLock(c);
    r = run(t.path, q(THORLX_COMPARE_EXE) + " --scenarios " + heel1 + " --measurements " + q(t.path / "meas") +
                        " --out " + q(c.out) + " --quiet");
    EXPECT_NE(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("being written by another run"), std::string::npos) << r.err;
    releaseLock(c);
    expectUntouched(c, t.path, "compare, second writer");
}

TEST(ToolOutputs, ThorlxCalibrateDiagnoseAndMonitorLeaveTheFolderAsItWas) {
    TempDir t;
    const std::string model = q(kSource + "/models/thorlx_left.urdf"), heel2 = q(kSource + "/data/measurements/heel2");
    const std::string calibrate = q(THORLX_CALIBRATE_EXE) + " --model " + model + " --measurements " + heel2 +
                                  " --params tibia_compliance_spring.K0 --max-iterations 1";
    Prepared p = prepared(t.path, "cal_out");
    ToolRun r = run(t.path, calibrate + " --threads 0 --out " + q(p.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "calibrate, bad option");
    holdLock(p);
    r = run(t.path, calibrate + " --out " + q(p.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("being written by another run"), std::string::npos) << r.err;
    releaseLock(p);
    expectUntouched(p, t.path, "calibrate, second writer");
    r = run(t.path, calibrate + " --out " + q(p.out), 256);  // the reports do not fit
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(r.err.find("cannot write") != std::string::npos || r.err.find("File too large") != std::string::npos) << r.err;
    expectUntouched(p, t.path, "calibrate, full disk");
    r = run(t.path, calibrate + " --channel-weight 11KNEELE00THFOZD=2 --out " + q(p.out));  // no test measures it: a typo
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--channel-weight 11KNEELE00THFOZD"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "calibrate, unknown channel code");

    Prepared d = prepared(t.path, "diag_out");
    const std::string diagnose = q(THORLX_DIAGNOSE_EXE) + " --model " + model + " --measurements " + heel2;
    r = run(t.path, diagnose + " --max-effects x --out " + q(d.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--max-effects"), std::string::npos) << r.err;
    holdLock(d);
    r = run(t.path, diagnose + " --out " + q(d.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("being written by another run"), std::string::npos) << r.err;
    releaseLock(d);
    expectUntouched(d, t.path, "diagnose, second writer");
    r = run(t.path, diagnose + " --base tibia_compliance_spring.K00 --out " + q(d.out));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--base: unknown parameter 'tibia_compliance_spring.K00'"), std::string::npos) << r.err;
    expectUntouched(d, t.path, "diagnose, parameter typo");
    // The base fit alone (no candidate), about 8 s; its reports (about 9 MB) do not fit in 1 MiB.
    r = run(t.path, diagnose + " --max-effects 0 --no-families --no-excite --out " + q(d.out), 1024);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(r.err.find("cannot write") != std::string::npos || r.err.find("File too large") != std::string::npos) << r.err;
    expectUntouched(d, t.path, "diagnose, full disk");

    // thorlx-monitor --log-to-iso on a log of a run: bad input, full disk, second writer.
    const fs::path log = t.path / "run.lcmlog";
    ASSERT_EQ(run(t.path, q(THORLX_SIM_EXE) + " " + q(kSource + "/data/scenarios/heel1.json") + " --out " +
                              q(t.path / "sim") + " --quiet --lcm " + q("file://" + log.string() + "?mode=w"))
                  .status,
              0);
    Prepared m = prepared(t.path, "mon_out");
    r = run(t.path, q(THORLX_MONITOR_EXE) + " --log-to-iso " + q(t.path / "no_such.lcmlog") + " --out " + q(m.out));
    EXPECT_EQ(r.status, 2) << r.err;
    expectUntouched(m, t.path, "monitor, bad input");
    r = run(t.path, q(THORLX_MONITOR_EXE) + " --log-to-iso " + q(log) + " --out " + q(m.out), 64);
    EXPECT_NE(r.status, 0) << r.err;
    expectUntouched(m, t.path, "monitor, full disk");
    holdLock(m);
    r = run(t.path, q(THORLX_MONITOR_EXE) + " --log-to-iso " + q(log) + " --out " + q(m.out));
    EXPECT_NE(r.status, 0) << r.err;
    releaseLock(m);
    expectUntouched(m, t.path, "monitor, second writer");
}

// A fit that cannot be a result exits 1 with its cause and writes nothing; a parameter
// starting at 0 is fitted (the bundled Achilles tests hide 150 N of hysteresis, and the
// model's hysteresis_force is 0: the catalogue's range gives its scale).
TEST(ToolOutputs, ThorlxCalibrateNeverPassesOffAFailedFitAndFitsFromZero) {
    TempDir t;
    const std::string model = q(kSource + "/models/thorlx_left.urdf");
    Prepared p = prepared(t.path, "cal_out");
    // The tibia skin's scale while its model option is off: nothing responds to it.
    ToolRun r = run(t.path, q(THORLX_CALIBRATE_EXE) + " --model " + model + " --measurements " +
                                q(kSource + "/data/measurements/heel2") + " --params tibia_skin.force_scale --out " + q(p.out));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("the fit failed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("do not respond"), std::string::npos) << r.err;
    expectUntouched(p, t.path, "calibrate, failed fit");

    const fs::path out = t.path / "fit";
    r = run(t.path, q(THORLX_CALIBRATE_EXE) + " --model " + model + " --measurements " +
                        q(kSource + "/data/measurements/achilles1") + " --params achilles_cable.hysteresis_force --out " + q(out));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("starts at 0: bounds [0, 1000] N from the catalogue effect achilles_hysteresis"), std::string::npos)
        << r.err;
    const nlohmann::json j = nlohmann::json::parse(readText(out / "calibration.json"));
    EXPECT_NEAR(j["params"]["achilles_cable.hysteresis_force"]["value"].get<double>(), 150, 15) << j.dump(2);
}
