#include "thorlx/compare/comparison_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "io/text.h"
#include "thorlx/compare/event_phases.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/signal/iso18571.h"

using nlohmann::json;

namespace thorlx::compare {
namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json qualityJson(const ChannelQuality& q) {
    json spikes = json::array();
    for (double t : q.spike_times) spikes.push_back(num(t));
    return {{"iso_code", q.code},
            {"file", q.file},
            {"data_status", q.status},
            {"excluded", q.excluded},
            {"pre_event_samples", q.pre_event_samples},
            {"zeroed", q.zeroed},
            {"pre_event_offset", q.pre_event_noise < 0 ? json(nullptr) : num(q.offset)},
            {"pre_event_noise_rms", q.pre_event_noise < 0 ? json(nullptr) : num(q.pre_event_noise)},
            {"spike_times_s", spikes},
            {"clipped_samples", q.clipped_samples},
            {"clip_level", q.clipped_samples ? num(q.clip_level) : json(nullptr)},
            {"mains_hum", q.hum_hz > 0 ? json{{"hz", q.hum_hz}, {"amplitude", num(q.hum_amplitude)}} : json(nullptr)},
            {"dropout_times_s", q.dropout_times},
            {"dropout_samples", q.dropout_samples},
            {"polarity_correlation", q.polarity_correlation < 0 ? num(q.polarity_correlation) : json(nullptr)},
            {"findings", q.findings}};
}

// V&V 20 of one channel: the rms figures and the verdict (the per-sample bands are in
// the processed curves, --write-processed), null when not assessed.
json validationJson(const ChannelValidation& v) {
    if (v.verdict == ValidationVerdict::kNotAssessed && v.note.empty()) return json();
    return {{"verdict", toString(v.verdict)},     {"error_rms", num(v.error_rms)},
            {"u_num_rms", num(v.u_num_rms)},       {"u_input_rms", num(v.u_input_rms)},
            {"u_input_sampled_rms", num(v.u_input_sampled_rms)},
            {"u_data_rms", num(v.u_data_rms)},     {"u_val_rms", num(v.u_val_rms)},
            {"normalized_rms", num(v.normalized_rms)}, {"coverage", num(v.coverage)},
            {"data_method", v.data_method},        {"note", v.note}};
}

json channelJson(const ChannelComparison& c) {
    json phases = json::array();
    for (const PhaseSpan& s : phaseSpans(c.phases))
        phases.push_back({{"phase", toString(s.phase)},
                          {"t_start_s", num(c.t0 + static_cast<double>(s.first) * c.dt)},
                          {"t_end_s", num(c.t0 + static_cast<double>(s.last) * c.dt)}});
    json windows = json::array();
    for (const FailureWindow& w : c.windows)
        windows.push_back({{"corridor", toString(w.corridor)},
                           {"t_start_s", num(w.t_start)},
                           {"t_end_s", num(w.t_end)},
                           {"phase", toString(w.phase)},
                           {"max_deviation", num(w.max_deviation)}});
    json states = json::array();
    for (const StateResidual& r : c.residuals) states.push_back(r.state_quantity);
    const auto& i = c.iso;
    const auto& k = c.cora;
    return {
        {"iso_code", c.iso_code},
        {"sim_code", c.sim_code},
        {"name", c.name},
        {"unit", c.unit},
        {"quantity", c.quantity},
        {"measured_file", c.measured_file},
        {"negated", c.negated},
        {"cfc", c.cfc},
        {"test_prefiltered_cfc", c.test_prefiltered_cfc},
        {"test_filtered", c.test_filtered},
        {"sim_referenced_to_rest", c.sim_referenced},
        {"sim_rest_before_s", num(c.sim_rest_before)},
        {"repeat_sigma", c.repeat_sigma > 0 ? json(num(c.repeat_sigma)) : json()},
        {"weight", num(c.weight)},
        {"time_base", {{"t0_s", num(c.t0)}, {"dt_s", num(c.dt)}, {"n", c.test.size()}}},
        {"lab_instants", c.lab.n ? json{{"t0_s", num(c.lab.t0)}, {"dt_s", num(c.lab.dt)}, {"n", c.lab.n}} : json()},
        {"iso18571",
         {{"corridor", num(i.corridor)},
          {"phase", num(i.phase)},
          {"magnitude", num(i.magnitude)},
          {"slope", num(i.slope)},
          {"overall", num(i.overall)},
          {"grade", signal::iso18571Grade(i.overall)},
          {"shift_samples", i.shift_samples},
          {"shift_s", num(static_cast<double>(i.shift_samples) * c.dt)},
          {"correlation", num(i.correlation)},
          {"magnitude_error", num(i.magnitude_error)},
          {"slope_error", num(i.slope_error)},
          {"overlap_length", i.overlap_length}}},
        {"cora",
         {{"corridor", num(k.corridor)},
          {"phase", num(k.phase)},
          {"size", num(k.size)},
          {"progression", num(k.progression)},
          {"cross_correlation", num(k.cross_correlation)},
          {"overall", num(k.overall)},
          {"shift_samples", k.shift_samples},
          {"max_cross_correlation", num(k.max_cross_correlation)}}},
        {"peak_error", num(c.peak_error)},
        {"time_of_peak_error_s", num(c.time_of_peak_error)},
        {"nrmse", num(c.nrmse)},
        {"error_kind", toString(c.error_kind)},
        {"corridor_half_width",
         {{"inner", num(c.inner_half_width.empty() ? 0.0 : c.inner_half_width.front())},
          {"outer", num(c.outer_half_width.empty() ? 0.0 : c.outer_half_width.front())}}},
        {"phases", phases},
        {"windows", windows},
        {"residual_states", states},
        {"validation", validationJson(c.validation)},
    };
}

}  // namespace

std::string comparisonJson(const Comparison& c, int indent) {
    json tests = json::array();
    for (const CrashTestComparison& t : c.tests) {
        json channels = json::array();
        for (const ChannelComparison& ch : t.channels) channels.push_back(channelJson(ch));
        json criteria = json::array();
        for (const CriterionComparison& k : t.criteria) {
            json e = {{"id", k.id}, {"name", k.name}, {"unit", k.unit}, {"how", k.how}, {"channels", k.channels},
                      {"available", k.available}, {"note", k.note}};
            if (k.available)
                e.update({{"test", num(k.test)}, {"model", num(k.model)}, {"error_percent", num(k.error_percent)},
                          {"test_time_s", num(k.test_time)}, {"model_time_s", num(k.model_time)}, {"cfc", k.cfc}});
            const CriterionValidation& v = k.validation;
            if (v.verdict != ValidationVerdict::kNotAssessed || !v.note.empty())
                e["validation"] = {{"verdict", toString(v.verdict)}, {"error", num(v.error)}, {"u_num", num(v.u_num)},
                                   {"u_input", num(v.u_input)}, {"u_input_sampled", num(v.u_input_sampled)},
                                   {"u_data", num(v.u_data)}, {"u_val", num(v.u_val)}, {"note", v.note}};
            criteria.push_back(e);
        }
        json quality = json::array();
        for (const ChannelQuality& q : t.data_quality) quality.push_back(qualityJson(q));
        json scatter = json::array();
        for (const RepeatScatter& s : t.repeats.channels)
            scatter.push_back({{"iso_code", s.code}, {"unit", s.unit}, {"repeats", s.repeats}, {"scatter_rms", num(s.scatter_rms)},
                               {"peak", num(s.peak)}, {"scatter_fraction", num(s.scatter_fraction)},
                               {"iso_between", s.iso_between < 0 ? json() : json(num(s.iso_between))}});
        const json repeats = {{"folders", t.repeats.folders}, {"files", t.repeats.files},
                              {"onset_channel", t.repeats.onset_channel}, {"shifts_s", t.repeats.shifts},
                              {"channels", scatter}, {"findings", t.repeats.findings}};
        tests.push_back({{"test", t.test},
                         {"criteria", criteria},
                         {"weight", num(t.weight)},
                         {"iso_total", num(t.iso_total)},
                         {"cora_total", num(t.cora_total)},
                         {"measurement", t.measurement},
                         {"simulation", t.simulation},
                         {"time_zero",
                          {{"method", t.time_zero_method},
                           {"channel", t.onset_channel},
                           {"test_onset_s", num(t.test_onset)},
                           {"sim_onset_s", num(t.sim_onset)},
                           {"shift_s", num(t.time_shift)}}},
                         {"missing_channels", t.missing_channels},
                         {"unrated_channels", t.unrated_channels},
                         {"data_quality", quality},
                         {"repeats", repeats},
                         {"validation", t.validation.done
                                            ? json{{"standard", "ASME V&V 20-2009"},
                                                   {"inputs", t.validation.inputs_source},
                                                   {"parameters", t.validation.parameters},
                                                   {"sigma", t.validation.sigma},
                                                   {"k", num(t.validation.k)},
                                                   {"samples", t.validation.samples},
                                                   {"simulations", t.validation.simulations},
                                                   {"numerical", t.validation.numerical},
                                                   {"wall_s", num(t.validation.wall_s)},
                                                   {"warnings", t.validation.warnings}}
                                            : json()},
                         {"channels", channels}});
    }
    json ranking = json::array();
    for (std::size_t r = 0; r < c.ranking.size(); ++r) {
        const auto [ti, ci] = c.ranking[r];
        const CrashTestComparison& t = c.tests.at(static_cast<std::size_t>(ti));
        const ChannelComparison& ch = t.channels.at(static_cast<std::size_t>(ci));
        ranking.push_back({{"rank", r + 1},
                           {"test", t.test},
                           {"iso_code", ch.iso_code},
                           {"iso_overall", num(ch.iso.overall)},
                           {"error_kind", toString(ch.error_kind)},
                           {"test_index", ti},
                           {"channel_index", ci}});
    }
    const json j = {{"format", "libthorlx-comparison-1"},
                    {"iso_total", num(c.iso_total)},
                    {"cora_total", num(c.cora_total)},
                    {"tests", tests},
                    {"ranking", ranking}};
    return j.dump(indent) + "\n";
}

void writeComparisonJson(const Comparison& c, const std::string& path) {
    io::writeFileAtomically(path, comparisonJson(c), "comparison JSON");
}

}  // namespace thorlx::compare
