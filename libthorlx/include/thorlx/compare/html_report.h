#pragma once
/// @file html_report.h
/// The HTML comparison report: one self-contained page (plotly.js and the data
/// inlined, no network access needed) that shows a Comparison at a glance.
///
/// Layout: a header with the overall ISO/TS 18571 and CORA totals and a table
/// of tests (ISO total, CORA total, worst channel); if the comparison has
/// progress points, a "Progress" section (ISO total on the left axis and cost
/// on a log right axis against step, the labels as hover and tick text, and a
/// table of the points); a "where it fails" table (every channel, worst ISO
/// rating first, with its kind of error and its failure windows: start-end in
/// ms, corridor, phase); then per test a section with per channel an overlay
/// of measurement and simulation against time (ms) with the ISO inner and
/// outer corridors as bands around the measurement, the failure windows shaded
/// (outer darker than inner) and each reference simulation
/// (ChannelComparison::sim_references) as a dashed line named by its label,
/// its sub-scores beside it, and the residual-against-state plots (residual
/// against each state, drawn in time order so that loops show, coloured by
/// event phase).
///
/// plotly.js is read from the file named by the environment variable
/// THORLX_PLOTLY_JS if it is set and not empty, else from the path fixed at
/// build time by the CMake cache variable THORLX_PLOTLY_JS (default: Debian's
/// python3-plotly, /usr/share/python3-plotly/plotly.js).

#include <string>
#include <vector>

#include "thorlx/compare/comparison.h"

namespace thorlx::compare {

/// A table a tool adds to the report. Every cell is plain text (escaped on the page).
struct ReportTable {
    std::string caption;                        ///< above the table (may be empty)
    std::vector<std::string> columns;
    std::vector<bool> numeric;                  ///< per column, right-aligned (missing: false)
    std::vector<std::vector<std::string>> rows; ///< each as many cells as columns
    std::vector<bool> marked;                   ///< per row, highlighted (e.g. the accepted candidate)
    std::size_t shown_rows = 0;                 ///< rows shown before the rest is folded (0: all)
};

/// A section a tool adds to the report, after the injury criteria and before
/// the progress plot (e.g. a diagnosis: its rounds' candidate tables and what remains).
struct ReportSection {
    std::string id;                       ///< HTML id (letters, digits, '-')
    std::string title;
    std::vector<std::string> paragraphs;  ///< plain text, before the tables
    std::vector<ReportTable> tables;
};

struct HtmlReportOptions {
    std::string title = "libthorlx comparison";
    std::vector<ReportSection> sections;
};

/// Writes one self-contained HTML file (opens offline: scripts and data inlined). Atomic: temp + rename.
/// @throws thorlx::Error if plotly.js is missing or unreadable (the path and
///         the package to install named), if the comparison is inconsistent
///         (curve lengths that disagree, reference curves included; a
///         ranking entry out of range; test and channel named; a section's
///         table row of the wrong width or an id that is not letters, digits and
///         '-'), or if the file cannot be written (path named).
void writeHtmlReport(const Comparison& c, const std::string& path, const HtmlReportOptions& o = {});

}  // namespace thorlx::compare
