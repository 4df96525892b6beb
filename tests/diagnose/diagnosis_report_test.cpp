// The diagnosis as a report section (thorlx/diagnose/diagnosis_report.h), from
// a Diagnosis built by hand: what was accepted and what remains in words, the
// steps with their real timings, one candidate table per round with the
// accepted row marked and the long tail folded, the located forces; and the
// section on the HTML page (escaped, before the progress plot).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "thorlx/diagnose/diagnosis_report.h"
#include "thorlx/error.h"

using namespace thorlx;
namespace fs = std::filesystem;

namespace {

diagnose::CandidateResult candidate(const std::string& name, double share, bool refitted, bool accepted) {
    diagnose::CandidateResult c;
    c.effect.name = name;
    c.effect.kind = "hysteresis";
    c.explained_share = share;
    c.survival = 0.8;
    c.refitted = refitted;
    c.accepted = accepted;
    c.strength = 149.04;
    c.strength_stderr = 0.52;
    c.delta_ic = refitted ? -1234.4 : std::nan("");
    c.error_after_refit = refitted ? 42.0 : std::nan("");
    c.lookalikes = {"achilles_damping"};
    c.verdict = accepted ? diagnose::Verdict::kAccepted : diagnose::Verdict::kExplainsTooLittle;
    return c;
}

diagnose::Diagnosis makeDiagnosis() {
    diagnose::Diagnosis d;
    d.accepted = {"achilles_hysteresis"};
    d.noise_floor = 10.5;
    d.simulations = 321;
    d.wall_s = 98.7;
    d.steps = {{"base", 5000, 0.95, 476.2, 20.5}, {"+ achilles_hysteresis", 12, 0.9948, 1.14, 61.24}};
    diagnose::DiagnosisRound r1{1, {}, "achilles_hysteresis", 61.0};
    r1.screened.push_back(candidate("achilles_hysteresis", 0.91, true, true));
    for (int i = 0; i < 14; ++i) r1.screened.push_back(candidate("effect_<" + std::to_string(i) + ">", 0.01 * i, i < 2, false));
    diagnose::DiagnosisRound r2{2, {candidate("heel_pad_damping", 0.02, false, false)}, "", 90.0};
    d.rounds = {r1, r2};
    d.residual_kind.kind = "noise";
    d.residual_kind.where = "at the noise floor (cost 1.14 times it)";
    diagnose::LocatedDiscrepancy l;
    l.test = "ball1";
    l.joint = "ankle_dorsi";
    l.explained_share = 0.12;
    l.kind = "damping-like";
    l.law = {{"dq/dt", 0.75, 0.7, 0.8}};
    l.law_r2 = 0.4;
    d.located = {l};
    return d;
}

}  // namespace

TEST(DiagnosisReport, SaysWhatWasAcceptedWhatRemainsAndHowLongItTook) {
    const compare::ReportSection s = diagnose::diagnosisReportSection(makeDiagnosis());
    EXPECT_EQ(s.id, "diagnosis");
    ASSERT_EQ(s.paragraphs.size(), 3u);
    EXPECT_EQ(s.paragraphs[0], "Accepted, in order: achilles_hysteresis.");
    EXPECT_NE(s.paragraphs[1].find("noise"), std::string::npos);
    EXPECT_NE(s.paragraphs[1].find("at the noise floor (cost 1.14 times it)"), std::string::npos);
    EXPECT_NE(s.paragraphs[2].find("321 simulations in 98.7 s"), std::string::npos);
    // Steps, two rounds, the located force.
    ASSERT_EQ(s.tables.size(), 4u);
    const compare::ReportTable& steps = s.tables[0];
    ASSERT_EQ(steps.rows.size(), 2u);
    EXPECT_EQ(steps.rows[1][0], "+ achilles_hysteresis");
    EXPECT_EQ(steps.rows[1].back(), "61.2");  // real elapsed time, not 0.0
    EXPECT_EQ(steps.rows[0].back(), "20.5");
}

TEST(DiagnosisReport, OneCandidateTablePerRoundWithTheAcceptedMarked) {
    const compare::ReportSection s = diagnose::diagnosisReportSection(makeDiagnosis());
    const compare::ReportTable& r1 = s.tables[1];
    EXPECT_NE(r1.caption.find("Round 1: accepted achilles_hysteresis (15 candidates"), std::string::npos) << r1.caption;
    ASSERT_EQ(r1.rows.size(), 15u);
    EXPECT_EQ(r1.shown_rows, diagnose::kCandidateRowsShown);
    ASSERT_EQ(r1.marked.size(), 15u);
    EXPECT_TRUE(r1.marked[0]);
    EXPECT_FALSE(r1.marked[1]);
    const std::vector<std::string>& row = r1.rows[0];
    ASSERT_EQ(row.size(), r1.columns.size());
    EXPECT_EQ(row[0], "achilles_hysteresis");
    EXPECT_EQ(row[2], "91.0");                 // explained share, %
    EXPECT_EQ(row[4], "-1234");                // the information criterion's change
    EXPECT_EQ(row[5], "149 \u00b1 0.52");      // strength ± standard error
    EXPECT_EQ(row[7], "yes");
    EXPECT_EQ(row[8], "achilles_damping");     // look-alikes
    // Not refitted: no strength, no IC.
    EXPECT_EQ(r1.rows[5][5], "\u2013");
    EXPECT_EQ(r1.rows[5][4], "\u2013");
    EXPECT_EQ(r1.rows[5][9], "not refitted: explains too little");  // the verdict in words (Verdict::kExplainsTooLittle)
    const compare::ReportTable& r2 = s.tables[2];
    EXPECT_NE(r2.caption.find("Round 2: nothing passed"), std::string::npos);
    EXPECT_EQ(s.tables[3].rows.at(0).at(4), "0.75 dq/dt");
}

TEST(DiagnosisReport, TheSectionIsOnThePageBeforeTheProgressPlot) {
    const diagnose::Diagnosis d = makeDiagnosis();
    compare::Comparison c;
    c.progress = {{0, "base", 5000, 0.95, 20.5}, {1, "+ achilles_hysteresis", 12, 0.9948, 61.24}};
    compare::HtmlReportOptions o;
    o.sections = {diagnose::diagnosisReportSection(d)};
    const fs::path file = fs::temp_directory_path() / ("thorlx-diagnosis-report-" + std::to_string(::getpid()) + ".html");
    compare::writeHtmlReport(c, file.string(), o);
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string page = ss.str();
    fs::remove(file);
    const auto sec = page.find("<section class=\"extra\" id=\"diagnosis\">");
    ASSERT_NE(sec, std::string::npos);
    EXPECT_LT(sec, page.find("<h2>Progress</h2>"));
    EXPECT_NE(page.find("effect_&lt;3&gt;"), std::string::npos);  // escaped
    EXPECT_EQ(page.find("effect_<3>"), std::string::npos);
    EXPECT_NE(page.find("<tr class=\"marked\"><td>achilles_hysteresis</td>"), std::string::npos);
    EXPECT_NE(page.find("<details><summary>3 more</summary>"), std::string::npos);  // 15 rows, 12 shown
    // The progress table shows the real elapsed times.
    EXPECT_NE(page.find("<td class=\"num\">61.2</td></tr>"), std::string::npos);
}

TEST(DiagnosisReport, AMalformedSectionIsAnError) {
    compare::HtmlReportOptions o;
    o.sections = {diagnose::diagnosisReportSection(makeDiagnosis())};
    o.sections[0].tables[1].rows[3].pop_back();
    const fs::path never = fs::temp_directory_path() / "thorlx-never-written-diagnosis.html";
    try {
        compare::writeHtmlReport(compare::Comparison{}, never.string(), o);
        FAIL() << "expected thorlx::Error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("row 4 has 9 cells for 10 columns"), std::string::npos) << what;
        EXPECT_NE(what.find("Round 1"), std::string::npos) << what;
    }
    o.sections = {diagnose::diagnosisReportSection(makeDiagnosis())};
    o.sections[0].id = "a b\"";
    EXPECT_THROW(compare::writeHtmlReport(compare::Comparison{}, never.string(), o), Error);
    EXPECT_FALSE(fs::exists(never));
}
