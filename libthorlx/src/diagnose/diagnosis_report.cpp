#include "thorlx/diagnose/diagnosis_report.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace thorlx::diagnose {
namespace {

/// printf-style "%.<digits>g"; an en dash for a number that is not there (NaN).
std::string num(double x, int digits = 4) {
    if (!std::isfinite(x)) return "\u2013";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    return buf;
}

std::string fixed(double x, int decimals) {
    if (!std::isfinite(x)) return "\u2013";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return buf;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? "\u2013" : s;
}

compare::ReportTable stepsTable(const Diagnosis& d) {
    compare::ReportTable t;
    t.caption = "Steps: the error falling";
    t.columns = {"step", "cost", "\u00d7 noise floor", "ISO/TS 18571 total", "elapsed [s]"};
    t.numeric = {false, true, true, true, true};
    for (const DiagnosisStep& s : d.steps)
        t.rows.push_back({s.label, num(s.cost, 6), fixed(s.floor_multiple, 2), fixed(s.iso_total, 4), fixed(s.elapsed_s, 1)});
    return t;
}

compare::ReportTable roundTable(const DiagnosisRound& r) {
    compare::ReportTable t;
    t.caption = "Round " + std::to_string(r.round) + ": " +
                (r.accepted.empty() ? std::string("nothing passed") : "accepted " + r.accepted) + " (" +
                std::to_string(r.screened.size()) + " candidates screened; " + fixed(r.elapsed_s, 1) + " s from the start)";
    t.columns = {"candidate", "kind", "explained share [%]", "survival", "\u0394IC", "strength \u00b1 s.e. (SI)",
                 "cost after refit", "accepted", "look-alikes", "verdict"};
    t.numeric = {false, false, true, true, true, true, true, false, false, false};
    t.shown_rows = kCandidateRowsShown;
    for (const CandidateResult& c : r.screened) {
        const std::string strength =
            c.refitted ? num(c.strength) + " \u00b1 " + num(c.strength_stderr, 2) : std::string("\u2013");
        t.rows.push_back({c.effect.name, c.effect.kind.empty() ? c.effect.family : c.effect.kind,
                          fixed(100 * c.explained_share, 1), fixed(c.survival, 2),
                          c.refitted ? num(c.delta_ic) : "\u2013", strength,
                          c.refitted ? num(c.error_after_refit, 5) : "\u2013", c.accepted ? "yes" : "no",
                          joined(c.lookalikes), c.verdict == Verdict::kPending ? "\u2013" : c.verdictText()});
        t.marked.push_back(c.accepted);
    }
    return t;
}

compare::ReportTable locatedTable(const Diagnosis& d) {
    compare::ReportTable t;
    t.caption = "Where a generalized force would explain what remains";
    t.columns = {"test", "joint", "explained share [%]", "kind", "law", "law R\u00b2"};
    t.numeric = {false, false, true, false, false, true};
    for (const LocatedDiscrepancy& l : d.located) {
        std::string law;
        for (const LawTerm& term : l.law) law += (law.empty() ? "" : " + ") + num(term.coefficient) + " " + term.feature;
        t.rows.push_back({l.test, l.joint, fixed(100 * l.explained_share, 1), l.kind.empty() ? "\u2013" : l.kind,
                          law.empty() ? "\u2013" : law, fixed(l.law_r2, 2)});
    }
    return t;
}

}  // namespace

compare::ReportSection diagnosisReportSection(const Diagnosis& d) {
    compare::ReportSection s;
    s.id = "diagnosis";
    s.title = "Diagnosis";
    std::string accepted;
    for (const std::string& a : d.accepted) accepted += (accepted.empty() ? "" : ", then ") + a;
    s.paragraphs.push_back(accepted.empty() ? "Accepted: nothing (no candidate passed)."
                                            : "Accepted, in order: " + accepted + ".");
    s.paragraphs.push_back("What remains: " + d.residual_kind.kind + " \u2014 " + d.residual_kind.where + ".");
    s.paragraphs.push_back("Noise floor (the cost noise alone leaves, read from the data): " + num(d.noise_floor, 6) +
                           "; validation floor (ASME V&V 20: the noise plus the fitted parameters' uncertainty): " +
                           num(d.validation_floor, 6) + ", the final cost " + fixed(d.residual_kind.validation_multiple, 2) +
                           " times it; " + std::to_string(d.simulations) + " simulations in " + fixed(d.wall_s, 1) +
                           " s of wall time.");
    s.tables.push_back(stepsTable(d));
    for (const DiagnosisRound& r : d.rounds) s.tables.push_back(roundTable(r));
    if (!d.located.empty()) s.tables.push_back(locatedTable(d));
    return s;
}

}  // namespace thorlx::diagnose
