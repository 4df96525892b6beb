// The diagnosis's thresholds are one validated policy (DiagnosisOptions::validate):
// a value out of its range is refused naming the field, before any simulation.

#include <limits>

#include <gtest/gtest.h>

#include "thorlx/diagnose/diagnosis.h"
#include "thorlx/error.h"

using namespace thorlx;

TEST(DiagnosisOptions, TheDefaultsAreValid) { EXPECT_NO_THROW(diagnose::DiagnosisOptions().validate()); }

TEST(DiagnosisOptions, AThresholdOutOfRangeIsRefusedByName) {
    auto refused = [](auto set, const std::string& field) {
        diagnose::DiagnosisOptions o;
        set(o);
        try {
            o.validate();
            ADD_FAILURE() << field << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(field + " = "), std::string::npos) << e.what();
        }
    };
    refused([](auto& o) { o.min_share = 1.5; }, "min_share");
    refused([](auto& o) { o.min_error_drop = -0.1; }, "min_error_drop");
    refused([](auto& o) { o.noise_multiple = 0; }, "noise_multiple");
    refused([](auto& o) { o.refit_count = -1; }, "refit_count");
    refused([](auto& o) { o.describe_share = 2; }, "describe_share");
    refused([](auto& o) { o.learned_law_min_r2 = -1; }, "learned_law_min_r2");
    refused([](auto& o) { o.replace_cost_ratio = -0.7; }, "replace_cost_ratio");
    refused([](auto& o) { o.min_delta_ic = std::numeric_limits<double>::infinity(); }, "min_delta_ic");
}

TEST(DiagnosisOptions, ADiagnosisWithABadPolicyStopsBeforeItRuns) {
    diagnose::DiagnosisOptions o;
    o.lookalike_cosine = 1.2;
    const std::vector<calibrate::MeasuredCrashTest> one(1);
    try {
        diagnose::diagnose(ModelDescription{}, one, {}, ChannelTable{}, o);
        ADD_FAILURE() << "ran";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("lookalike_cosine"), std::string::npos) << e.what();
    }
}
