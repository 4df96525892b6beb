#include "thorlx/compare/data_quality.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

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
// smallest non-zero one, @p quantum (a quantized record's step, where most differences are zero).
double typicalChange(const std::vector<double>& x, double& quantum) {
    std::vector<double> d;
    d.reserve(x.size());
    quantum = 0;
    for (std::size_t i = 1; i < x.size(); ++i) {
        d.push_back(std::fabs(x[i] - x[i - 1]));
        if (d.back() > 0 && (quantum == 0 || d.back() < quantum)) quantum = d.back();
    }
    if (d.empty()) return 0;
    auto mid = d.begin() + long(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    return std::max(*mid, quantum);
}

// The amplitude of the sinusoid at f Hz fitted by least squares to (t, x) together with
// a mean and a linear drift, and the standard deviation of what the fit leaves.
void fitSinusoid(const std::vector<double>& t, const std::vector<double>& x, std::size_t n, double f, double& amplitude,
                 double& residual_sigma) {
    Eigen::MatrixXd B{Eigen::Index(n), 4};
    Eigen::VectorXd y{Eigen::Index(n)};
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Index r = Eigen::Index(i);
        B.row(r) << 1, t[i] - t[0], std::sin(2 * M_PI * f * t[i]), std::cos(2 * M_PI * f * t[i]);
        y(r) = x[i];
    }
    const Eigen::Vector4d c = B.colPivHouseholderQr().solve(y);
    amplitude = std::hypot(c(2), c(3));
    residual_sigma = n > 4 ? std::sqrt((B * c - y).squaredNorm() / double(n - 4)) : 0;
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
    double quantum = 0;
    const double typical = typicalChange(x, quantum);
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

    // Drop-outs: a value held for kDropoutRun samples or more, not the peak, jumped into and out of.
    if (typical > 0) {
        for (std::size_t i = 1; i + kDropoutRun < n; ++i) {
            if (x[i] != x[i - 1] && std::fabs(x[i]) < peak * (1 - 1e-12)) {
                std::size_t e = i;
                while (e + 1 < n && x[e + 1] == x[i]) ++e;
                const std::size_t run = e - i + 1;
                if (run >= kDropoutRun && e + 1 < n && std::fabs(x[i] - x[i - 1]) >= 10 * typical &&
                    std::fabs(x[e + 1] - x[e]) >= 10 * typical) {
                    q.dropout_times.push_back(mc.time[i]);
                    q.dropout_samples += run;
                    i = e;
                }
            }
        }
        if (!q.dropout_times.empty())
            q.findings.push_back(std::to_string(q.dropout_times.size()) + " drop-out(s), " + std::to_string(q.dropout_samples) +
                                 " samples held at one value, the first at " + g(q.dropout_times.front() * 1e3) +
                                 " ms (lab clock): a lost signal? (not repaired)");
    }

    // Pre-event segment: ending preEventGuard before the lab's time zero (the code's class).
    int cfc = 0;
    try {
        cfc = filterClassFromCode(mc.measured_code, mc.file);
    } catch (const Error&) {
        // processing.h refuses the code, naming it; here it is taken as unfiltered
    }
    const std::size_t m = preEventSamples(mc.time, cfc);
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
        // Mains hum, 50 or 60 Hz, where the segment is quiet and holds a period of it.
        for (const double f : {50.0, 60.0}) {
            if (mc.time[m - 1] - mc.time[0] < 1 / f || spread > 0.05 * peak) continue;
            double a = 0, sigma = 0;
            fitSinusoid(mc.time, x, m, f, a, sigma);
            if (a > 5 * sigma * std::sqrt(2.0 / double(m)) && a >= 1e-3 * peak && a > q.hum_amplitude)
                q.hum_hz = f, q.hum_amplitude = a;
        }
        if (q.hum_hz > 0)
            q.findings.push_back("mains hum: " + g(q.hum_hz) + " Hz, amplitude " + g(q.hum_amplitude) + " " + unit + " (" +
                                 g(100 * q.hum_amplitude / peak) + " % of the peak) in the pre-event segment");
        if (!zeroedDimension(mc.measured_code) || peak == 0) {
            // The level of an angle, displacement or velocity is the measurement; a record
            // zero throughout (an out-of-plane channel) has nothing to zero.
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

std::size_t preEventSamples(const std::vector<double>& t, int cfc) {
    const double guard = preEventGuard(cfc);
    std::size_t m = 0;
    while (m < t.size() && t[m] < -guard) ++m;
    return m;
}

void referenceToFirstSample(std::vector<double>& x) {
    if (x.empty()) return;
    const double x0 = x.front();
    for (double& v : x) v -= x0;
}

}  // namespace thorlx::compare
