#include "thorlx/compare/repeats.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "thorlx/compare/data_quality.h"
#include "thorlx/compare/time_zero.h"
#include "thorlx/error.h"
#include "thorlx/signal/iso18571.h"

namespace fs = std::filesystem;

namespace thorlx::compare {

std::pair<std::string, int> splitRepeatName(const std::string& name) {
    const auto us = name.rfind('_');
    if (us == std::string::npos || us == 0 || us + 1 == name.size() || name.size() - us > 7) return {name, 0};
    for (std::size_t i = us + 1; i < name.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(name[i]))) return {name, 0};
    const int n = std::stoi(name.substr(us + 1));
    if (n <= 0) return {name, 0};
    return {name.substr(0, us), n};
}

std::vector<std::string> findRepeatFolders(const std::string& dir, const std::string& test) {
    std::error_code ec;
    if (fs::is_directory(fs::path(dir) / test, ec)) return {(fs::path(dir) / test).string()};
    std::vector<std::pair<int, std::string>> found;
    if (fs::is_directory(dir, ec))
        for (const auto& e : fs::directory_iterator(dir, ec)) {
            if (!e.is_directory(ec)) continue;
            const auto [t, n] = splitRepeatName(e.path().filename().string());
            if (n > 0 && t == test) found.emplace_back(n, e.path().string());
        }
    std::sort(found.begin(), found.end());
    std::vector<std::string> out;
    for (auto& f : found) out.push_back(std::move(f.second));
    return out;
}

namespace {

// A repeat's channel as the comparison would take it, assessed once (data_quality.h):
// its quality (declared defect: q.excluded), its values zeroed and despiked, and
// despiked only (the mean's: zeroing is linear, it is done again on the mean).
struct Assessed {
    const MeasuredChannel* c = nullptr;
    ChannelQuality q;
    std::vector<double> zeroed;
    std::vector<double> despiked() const {
        std::vector<double> x = zeroed;
        if (q.zeroed)
            for (double& v : x) v += q.offset;
        return x;
    }
};
using AssessedSet = std::vector<Assessed>;  // in the set's channel order

AssessedSet assess(const MeasurementSet& s) {
    AssessedSet out(s.channels.size());
    for (std::size_t i = 0; i < s.channels.size(); ++i) {
        out[i].c = &s.channels[i];
        out[i].q = assessChannel(s.channels[i], out[i].zeroed);
    }
    return out;
}

bool impactorAcceleration(const std::string& code) {
    return code.size() == 16 && code.substr(2, 4) == "IMPA" && code.substr(12, 2) == "AC";
}

// The usable (not declared defect) channel of this code, or nullptr.
const Assessed* findCode(const AssessedSet& s, const std::string& code) {
    for (const auto& a : s)
        if (a.c->measured_code == code) return a.q.excluded ? nullptr : &a;
    return nullptr;
}

// The aligning channel's code in the first repeat (the file comment).
std::string aligningCode(const AssessedSet& first, const std::string& file) {
    for (const auto& a : first)
        if (impactorAcceleration(a.c->measured_code) && !a.q.excluded) return a.c->measured_code;
    std::string best;
    double peak = -1;
    for (const auto& a : first) {
        if (a.c->channel.unit != "N" || a.q.excluded) continue;
        double p = 0;
        for (double v : a.zeroed) p = std::max(p, std::fabs(v));
        if (p > peak) peak = p, best = a.c->measured_code;
    }
    if (best.empty())
        throw Error("repeats: " + file + " has neither an impactor accelerometer (IMPA..AC) nor a force channel "
                    "to align its repeats by");
    return best;
}

// Linear interpolation of (t, x) at tq, which lies within [t.front(), t.back()].
double at(const std::vector<double>& t, const std::vector<double>& x, double tq) {
    auto it = std::upper_bound(t.begin(), t.end(), tq);
    if (it == t.begin()) return x.front();
    if (it == t.end()) return x.back();
    const std::size_t j = std::size_t(it - t.begin());
    const double w = (tq - t[j - 1]) / (t[j] - t[j - 1]);
    return x[j - 1] + w * (x[j] - x[j - 1]);
}

// The shift s (repeat k's time t is the reference's t + s) within kRefineRange of @p s0
// that minimises the squared difference of the two curves from 2 ms before to 20 ms after
// the reference's onset, searched on a grid of a tenth of the reference's interval and
// refined by a parabola through the best three.
double refineShift(const std::vector<double>& tr, const std::vector<double>& xr, const std::vector<double>& tk,
                   const std::vector<double>& xk, double onset, double s0) {
    constexpr double kRefineRange = 5e-4;
    const double dt = (tr.back() - tr.front()) / double(tr.size() - 1);
    // The window's samples that every shift searched reads within repeat k's record.
    std::vector<std::size_t> window;
    for (std::size_t i = 0; i < tr.size(); ++i)
        if (tr[i] >= onset - 2e-3 && tr[i] <= onset + 20e-3 && tr[i] - s0 - kRefineRange >= tk.front() &&
            tr[i] - s0 + kRefineRange <= tk.back())
            window.push_back(i);
    auto cost = [&](double s) {
        double c = 0;
        for (std::size_t i : window) {
            const double d = xr[i] - at(tk, xk, tr[i] - s);  // tr[i] - s: repeat k's own time
            c += d * d;
        }
        return c;
    };
    if (window.size() < 3) return s0;
    const double h = dt / 10;
    const int n = int(std::ceil(kRefineRange / h));
    int best = 0;
    double best_cost = cost(s0);
    std::vector<double> costs(std::size_t(2 * n + 1));
    for (int j = -n; j <= n; ++j) {
        costs[std::size_t(j + n)] = cost(s0 + j * h);
        if (costs[std::size_t(j + n)] < best_cost) best_cost = costs[std::size_t(j + n)], best = j;
    }
    double s = s0 + best * h;
    if (best > -n && best < n) {
        const double a = costs[std::size_t(best + n - 1)], b = costs[std::size_t(best + n)], c = costs[std::size_t(best + n + 1)];
        const double den = a - 2 * b + c;
        if (den > 0 && std::isfinite(den)) s += h * 0.5 * (a - c) / den;
    }
    return s;
}

}  // namespace

RepeatedMeasurement readRepeats(const std::vector<std::string>& folders, const std::string& test, const ChannelMap* map) {
    if (folders.empty()) throw Error("repeats: no measurement folder for test '" + test + "'");
    std::vector<MeasurementSet> sets;
    for (const std::string& f : folders) sets.push_back(readMeasurementSet(f, map));
    RepeatedMeasurement out;
    out.repeats.folders = folders;
    for (const auto& s : sets) out.repeats.files.push_back(s.file);
    if (sets.size() == 1) {
        out.set = std::move(sets.front());
        return out;
    }
    std::vector<AssessedSet> assessed;
    for (const auto& s : sets) assessed.push_back(assess(s));
    const std::string code = aligningCode(assessed.front(), sets.front().file);
    out.repeats.onset_channel = code;
    std::vector<const Assessed*> pulse;
    std::vector<double> onsets;
    for (std::size_t k = 0; k < sets.size(); ++k) {
        pulse.push_back(findCode(assessed[k], code));
        if (!pulse.back())
            throw Error("repeats of test '" + test + "': " + sets[k].file + " has no usable channel " + code +
                        ", which aligns them (the first repeat's impactor or largest force channel)");
        onsets.push_back(onsetTime(pulse.back()->c->time, pulse.back()->zeroed, kOnsetFraction, sets[k].file + " channel " + code));
    }
    // Refined by the whole pulse (an onset alone moves with hum and noise at its threshold).
    const Assessed& ref = *pulse.front();
    for (std::size_t k = 0; k < sets.size(); ++k)
        out.repeats.shifts.push_back(k == 0 ? 0.0
                                            : refineShift(ref.c->time, ref.zeroed, pulse[k]->c->time, pulse[k]->zeroed,
                                                          onsets.front(), onsets.front() - onsets[k]));

    MeasurementSet mean = sets.front();
    mean.test_name = test;
    for (MeasuredChannel& mc : mean.channels) {
        // The repeats with this channel, not declared defect; repeat k's time t_k is the
        // first's t_k + shift (Repeats::shifts).
        struct Member {
            const MeasuredChannel* c;
            const Assessed* a;
            double shift;
        };
        std::vector<Member> members;
        for (std::size_t k = 0; k < sets.size(); ++k)
            if (const Assessed* a = findCode(assessed[k], mc.measured_code)) members.push_back({a->c, a, out.repeats.shifts[k]});
        if (members.empty()) continue;  // defect in every repeat: stays as the first repeat has it
        double lo = -1e300, hi = 1e300;
        for (const auto& m : members) {
            lo = std::max(lo, m.c->time.front() + m.shift);
            hi = std::min(hi, m.c->time.back() + m.shift);
        }
        const MeasuredChannel& base = *members.front().c;
        std::vector<double> t, v;
        std::vector<std::vector<double>> clean(members.size());
        // The mean of the despiked repeats (interpolation would smear a spike over two
        // samples, where it is no spike any more), the scatter of the zeroed ones.
        std::vector<std::vector<double>> despiked_values;
        for (const auto& m : members) {
            despiked_values.push_back(m.a->despiked());
            for (const std::string& f : m.a->q.findings)
                if (f.find("single-sample spike") != std::string::npos)
                    out.repeats.findings.push_back(fs::path(m.c->file).parent_path().parent_path().filename().string() +
                                                   ", " + mc.measured_code + ": " + f + " before averaging");
        }
        for (std::size_t i = 0; i < base.time.size(); ++i) {
            const double tq = base.time[i] + members.front().shift;  // the first repeat's clock
            if (tq < lo - 1e-12 || tq > hi + 1e-12) continue;
            double sum = 0;
            for (std::size_t k = 0; k < members.size(); ++k) {
                const auto& m = members[k];
                sum += at(m.c->time, despiked_values[k], tq - m.shift);
                clean[k].push_back(at(m.c->time, m.a->zeroed, tq - m.shift));
            }
            t.push_back(tq);
            v.push_back(sum / double(members.size()));
        }
        if (t.size() < 2)
            throw Error("repeats of test '" + test + "': channel " + mc.measured_code +
                        " does not overlap in time across the repeats (" + folders.front() + " ...)");
        mc.time = std::move(t);
        mc.channel.values = std::move(v);
        mc.data_status = base.data_status;
        mc.accuracy_fraction = base.accuracy_fraction;  // one transducer's statement (a calibration's)
        mc.accuracy = base.accuracy;
        mc.file = base.file;

        RepeatScatter rs;
        rs.code = mc.measured_code;
        rs.unit = mc.channel.unit;
        rs.repeats = int(members.size());
        if (members.size() >= 2) {
            double ss = 0;
            std::size_t n = 0, first = mc.time.size();
            for (std::size_t i = 0; i < mc.time.size(); ++i) {
                if (mc.time[i] < 0) continue;
                first = std::min(first, i);
                double m = 0;
                for (const auto& c : clean) m += c[i];
                m /= double(clean.size());
                double var = 0;
                for (const auto& c : clean) var += (c[i] - m) * (c[i] - m);
                ss += var / double(clean.size() - 1);
                rs.peak = std::max(rs.peak, std::fabs(m));
                ++n;
            }
            if (n > 0) rs.scatter_rms = std::sqrt(ss / double(n));
            rs.scatter_fraction = rs.peak > 0 ? rs.scatter_rms / rs.peak : 0;
            if (n >= 3 && rs.peak > 0) {
                double sum = 0;
                int pairs = 0;
                for (std::size_t a = 0; a < clean.size(); ++a)
                    for (std::size_t b = a + 1; b < clean.size(); ++b) {
                        const std::vector<double> ta(clean[a].begin() + long(first), clean[a].end()),
                            tb(clean[b].begin() + long(first), clean[b].end());
                        // Each way round (ISO 18571 is not symmetric), averaged.
                        sum += signal::rateIso18571(ta, tb).overall + signal::rateIso18571(tb, ta).overall;
                        pairs += 2;
                    }
                rs.iso_between = sum / pairs;
            }
            mc.repeat_sigma = rs.scatter_rms / std::sqrt(double(members.size()));
        }
        out.repeats.channels.push_back(rs);
    }
    out.set = std::move(mean);
    return out;
}

}  // namespace thorlx::compare
