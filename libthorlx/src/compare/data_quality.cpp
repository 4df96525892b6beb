#include "thorlx/compare/data_quality.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/processing.h"
#include "thorlx/error.h"

namespace thorlx::compare {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

std::string g(double v) {
    std::ostringstream o;
    o.precision(4);
    o << v;
    return o.str();
}

// Accelerometers and load cells: the dimensions J211 zeroes by the pre-event mean.
bool zeroedDimension(const std::string& code) {
    if (code.size() != 16) return false;
    const std::string d = code.substr(12, 2);
    return d == "AC" || d == "FO" || d == "MO";
}

// The typical sample-to-sample change (the median absolute difference), at least the
// smallest non-zero one (a quantized record's step, where most differences are zero).
double typicalChange(const std::vector<double>& x) {
    std::vector<double> d;
    d.reserve(x.size());
    double quantum = 0;
    for (std::size_t i = 1; i < x.size(); ++i) {
        d.push_back(std::fabs(x[i] - x[i - 1]));
        if (d.back() > 0 && (quantum == 0 || d.back() < quantum)) quantum = d.back();
    }
    if (d.empty()) return 0;
    auto mid = d.begin() + long(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    return std::max(*mid, quantum);
}

}  // namespace

ChannelQuality assessChannel(const MeasuredChannel& mc, std::vector<double>& x) {
    ChannelQuality q;
    q.code = mc.measured_code;
    q.file = mc.file;
    q.status = mc.data_status;
    x = mc.channel.values;
    const std::string unit = mc.channel.unit;
    const std::string st = lower(q.status);
    if (st == "defect") {
        q.excluded = true;
        q.findings.push_back("declared 'Data status: defect' by the lab: read, not compared");
    } else if (!st.empty() && st != "ok") {
        q.findings.push_back("declared 'Data status: " + q.status + "' (not ok): compared, to be read with care");
    }
    const std::size_t n = x.size();
    if (n < 3) return q;

    // Spikes: one sample far from both neighbours, which agree with each other.
    const double typical = typicalChange(x);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double mid = 0.5 * (x[i - 1] + x[i + 1]);
        const double across = std::fabs(x[i + 1] - x[i - 1]);
        const double dev = std::fabs(x[i] - mid);
        if (dev > kSpikeFactor * std::max(across, 3 * typical) && dev > 0) {
            q.spike_times.push_back(mc.time[i]);
            x[i] = mid;
            ++i;  // the next sample's neighbour was the spike
        }
    }
    if (!q.spike_times.empty()) {
        std::string at;
        for (std::size_t k = 0; k < q.spike_times.size() && k < 5; ++k) at += (k ? ", " : "") + g(q.spike_times[k] * 1e3);
        q.findings.push_back(std::to_string(q.spike_times.size()) + " single-sample spike(s) at " + at +
                             (q.spike_times.size() > 5 ? ", ..." : "") +
                             " ms (lab clock): each replaced by its neighbours' mean");
    }

    double peak = 0;
    for (double v : x) peak = std::max(peak, std::fabs(v));

    // Clipping: runs of kClipRun or more samples at the largest magnitude, entered or left
    // by more than one quantization step (a quantized smooth peak dwells in one step).
    if (peak > 0) {
        double quantum = 0;
        for (std::size_t i = 1; i < n; ++i)
            if (const double d = std::fabs(x[i] - x[i - 1]); d > 0 && (quantum == 0 || d < quantum)) quantum = d;
        const auto steep = [&](std::size_t a, std::size_t b) { return std::fabs(x[b] - x[a]) > 1.5 * quantum; };
        std::size_t run = 0;
        for (std::size_t i = 0; i <= n; ++i) {
            const bool at = i < n && std::fabs(x[i]) >= peak * (1 - 1e-12);
            if (at) {
                if (run == 0) q.clip_level = x[i];
                ++run;
                continue;
            }
            const std::size_t start = i - run;  // the run is [start, i)
            if (run >= kClipRun && ((start > 0 && steep(start - 1, start)) || (i < n && steep(i - 1, i))))
                q.clipped_samples += run;
            run = 0;
        }
        if (q.clipped_samples > 0)
            q.findings.push_back(std::to_string(q.clipped_samples) + " samples flat at " + g(q.clip_level) + " " + unit +
                                 ", the record's largest magnitude: clipped at a range limit? (not repaired)");
    }

    // Pre-event segment: ending preEventGuard before the lab's time zero (the code's class).
    int cfc = 0;
    try {
        cfc = filterClassFromCode(mc.measured_code, mc.file);
    } catch (const Error&) {
        // processing.h refuses the code, naming it; here it is taken as unfiltered
    }
    const double guard = preEventGuard(cfc);
    std::size_t m = 0;
    while (m < n && mc.time[m] < -guard) ++m;
    q.pre_event_samples = m;
    if (m >= kMinPreEventSamples && mc.time[m - 1] - mc.time[0] >= 1e-3 - 1e-12) {
        double mean = 0;
        for (std::size_t i = 0; i < m; ++i) mean += x[i];
        mean /= double(m);
        double var = 0, spread = 0;
        for (std::size_t i = 0; i < m; ++i) {
            var += (x[i] - mean) * (x[i] - mean);
            spread = std::max(spread, std::fabs(x[i] - mean));
        }
        q.offset = mean;
        q.pre_event_noise = std::sqrt(var / double(m - 1));
        if (!zeroedDimension(mc.measured_code)) {
            // The level of an angle, displacement or velocity is the measurement.
        } else if (spread > 0.05 * peak) {
            q.findings.push_back("pre-event segment (" + std::to_string(m) + " samples) not quiet: it spans " +
                                 g(spread) + " " + unit + ", more than 5 % of the peak; not zeroed");
        } else {
            q.zeroed = true;
            for (double& v : x) v -= mean;
            q.findings.push_back("zeroed by its pre-event mean " + g(mean) + " " + unit + " (" + std::to_string(m) +
                                 " samples; noise " + g(q.pre_event_noise) + " " + unit + " rms)");
        }
    }
    return q;
}

double preEventGuard(int cfc) { return cfc > 0 ? std::max(1e-3, 0.6 / cfc) : 1e-3; }

void referenceToFirstSample(std::vector<double>& x) {
    if (x.empty()) return;
    const double x0 = x.front();
    for (double& v : x) v -= x0;
}

}  // namespace thorlx::compare
