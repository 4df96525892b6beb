#pragma once
/// @file totals.h
/// Totals of a comparison and the weights behind them.
///
///  - Per test: the weighted mean of its channels' ISO/TS 18571 overall
///    ratings (and, the same way, of their CORA ratings); channel weights
///    default to 1.
///  - Over all tests: the weighted mean of the test totals; test weights
///    default to 1 (equal).
///  - Ranking: every rated channel of every test, worst ISO overall rating
///    first (ties: earlier test, then earlier channel). Weights do not change
///    the ranking: a channel weighted 0 still fails where it fails.
///
/// Weights file (`thorlx-compare --weights FILE`): one entry a line,
///
///     ball1 2                      # test ball1 counts twice in the overall total
///     heel1/11TIBILELOTHFOZD 0.5   # one channel of heel1, half weight
///
/// fields separated by blanks or tabs; '#' starts a comment; blank lines are
/// skipped. The channel code matches like channels do (ignoring the last
/// character, the filter class), against the measured or the simulated code.
/// Weights are finite and >= 0. Errors name the file and line: a line that is
/// not "name weight", a weight that is not a number or is negative, an entry
/// given twice, and (when applied) a test or channel the comparison does not have.

#include <string>
#include <vector>

#include "thorlx/compare/comparison.h"

namespace thorlx::compare {

struct WeightEntry {
    std::string test;
    std::string channel;  ///< ISO code, empty for a test weight
    double weight = 1;
    int line = 0;
};

struct Weights {
    std::string file;
    std::vector<WeightEntry> entries;
};

/// Reads a weights file. @throws thorlx::Error naming the file and line.
Weights readWeights(const std::string& file);

/// Sets CrashTestComparison::weight and ChannelComparison::weight from @p w.
/// @throws thorlx::Error naming the file and line of an entry whose test or
///         channel is not in @p c.
void applyWeights(Comparison& c, const Weights& w);

/// Computes the test totals, the overall totals and the ranking.
/// @throws thorlx::Error naming the test when its channel weights sum to 0
///         (or it has no rated channel), or when the test weights sum to 0.
void computeTotals(Comparison& c);

}  // namespace thorlx::compare
