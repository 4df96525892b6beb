#pragma once
/// @file diagnosis_report.h
/// A diagnosis as a section of the HTML report (compare/html_report.h): what it
/// accepted and what remains (in words), the steps with their cost, ISO total and
/// real wall time, every round's candidate table (explained share, survival of
/// the projection, information criterion, strength ± standard error, accepted,
/// look-alikes, verdict), and where a generalized force would explain the rest.

#include "thorlx/compare/html_report.h"
#include "thorlx/diagnose/diagnosis.h"

namespace thorlx::diagnose {

/// Rows per round shown before the rest is folded (the best screened come first).
constexpr std::size_t kCandidateRowsShown = 12;

compare::ReportSection diagnosisReportSection(const Diagnosis& d);

}  // namespace thorlx::diagnose
