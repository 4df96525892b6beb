#include "thorlx/signal/cfc_filter.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "thorlx/channel_set.h"
#include "thorlx/error.h"

namespace thorlx::signal {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309504880;
/// SAE J211-1: design frequency of one pass = 2.0775 * CFC.
constexpr double kDesignFactor = 2.0775;
/// SAE J211-1: at least 10 ms of data beyond the region of interest.
constexpr double kPadSeconds = 0.010;
/// ... and at least this many time constants of the filter, so the start-up
/// transient of each pass has decayed to e^-10 before the real samples.
constexpr double kPadTimeConstants = 10.0;

std::string num(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

/// One two-pole pass over @p x, in place, started from the steady state for
/// x[0] (input and output histories equal to x[0]; the DC gain is 1).
void runPass(std::vector<double>& x, const CfcCoefficients& c) {
    if (x.empty()) return;
    double x1 = x[0], x2 = x[0];
    double y1 = x[0], y2 = x[0];
    for (double& v : x) {
        const double xi = v;
        const double yi = c.a0 * xi + c.a1 * x1 + c.a2 * x2 + c.b1 * y1 + c.b2 * y2;
        x2 = x1;
        x1 = xi;
        y2 = y1;
        y1 = yi;
        v = yi;
    }
}

}  // namespace

bool cfcSupported(double dt_s, double cfc) {
    return dt_s > 0 && std::isfinite(dt_s) && cfc > 0 && std::isfinite(cfc) && 2.0 * kPi * cfc * kDesignFactor * dt_s / 2.0 < kPi / 2.0;
}

CfcCoefficients cfcCoefficients(double dt_s, double cfc) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s))
        throw Error("CFC filter: sampling interval dt = " + num(dt_s) + " s (must be finite and > 0)");
    if (!(cfc > 0.0) || !std::isfinite(cfc))
        throw Error("CFC filter: channel frequency class CFC = " + num(cfc) + " (must be finite and > 0)");
    const double wd = 2.0 * kPi * cfc * kDesignFactor;
    const double half_angle = wd * dt_s / 2.0;
    if (!(half_angle < kPi / 2.0))
        throw Error("CFC filter: CFC " + num(cfc) + " has design frequency " + num(kDesignFactor * cfc) +
                    " Hz, not below the Nyquist frequency " + num(0.5 / dt_s) + " Hz of dt = " + num(dt_s) +
                    " s; sample faster (above " + num(2.0 * kDesignFactor * cfc) + " Hz) or use a lower CFC");
    const double wa = std::tan(half_angle);
    const double wa2 = wa * wa;
    const double d = 1.0 + kSqrt2 * wa + wa2;
    CfcCoefficients c;
    c.a0 = wa2 / d;
    c.a1 = 2.0 * c.a0;
    c.a2 = c.a0;
    c.b1 = -2.0 * (wa2 - 1.0) / d;
    c.b2 = (-1.0 + kSqrt2 * wa - wa2) / d;
    return c;
}

std::size_t cfcPadLength(std::size_t n, double dt_s, double cfc) {
    cfcCoefficients(dt_s, cfc);  // validates dt and cfc
    if (n <= 1) return 0;
    // Time constant of the envelope of the poles' impulse response.
    const double tau = kSqrt2 / (2.0 * kPi * kDesignFactor * cfc);
    const double seconds = std::max(kPadSeconds, kPadTimeConstants * tau);
    // ceil with a small tolerance so that 0.010/1e-4 = 100.0000000001 gives 100.
    const double want = std::ceil(seconds / dt_s - 1e-9);
    const double cap = static_cast<double>(n - 1);
    return static_cast<std::size_t>(std::min(std::max(want, 1.0), cap));
}

std::vector<double> filterCfc(const std::vector<double>& x, double dt_s, double cfc) {
    const CfcCoefficients c = cfcCoefficients(dt_s, cfc);
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isfinite(x[i]))
            throw Error("CFC filter: sample " + std::to_string(i) + " is " + num(x[i]) +
                        " (all samples must be finite)");
    const std::size_t n = x.size();
    if (n == 0) return {};

    const std::size_t p = cfcPadLength(n, dt_s, cfc);
    std::vector<double> w(n + 2 * p);
    // Leading pad: w[p-k] = 2*x[0] - x[k], k = p..1.
    for (std::size_t k = 1; k <= p; ++k) w[p - k] = 2.0 * x[0] - x[k];
    std::copy(x.begin(), x.end(), w.begin() + static_cast<std::ptrdiff_t>(p));
    // Trailing pad: w[p+n-1+k] = 2*x[n-1] - x[n-1-k], k = 1..p.
    for (std::size_t k = 1; k <= p; ++k) w[p + n - 1 + k] = 2.0 * x[n - 1] - x[n - 1 - k];

    runPass(w, c);                  // forward
    std::reverse(w.begin(), w.end());
    runPass(w, c);                  // backward, over the reversed forward output
    std::reverse(w.begin(), w.end());

    return std::vector<double>(w.begin() + static_cast<std::ptrdiff_t>(p),
                               w.begin() + static_cast<std::ptrdiff_t>(p + n));
}

void filterChannelSet(ChannelSet& set) {
    for (Channel& ch : set.channels) {
        if (ch.cfc == 0) continue;  // 0 = no filtering; negative classes are rejected below
        try {
            ch.values = filterCfc(ch.values, set.dt, static_cast<double>(ch.cfc));
        } catch (const Error& e) {
            throw Error("channel '" + ch.iso_code + "': " + e.what());
        }
    }
}

char cfcClassLetter(double cfc) {
    if (cfc == 0) return '0';
    if (cfc == 60) return 'D';
    if (cfc == 180) return 'C';
    if (cfc == 600) return 'B';
    if (cfc == 1000) return 'A';
    throw Error("CFC " + std::to_string(cfc) + " has no ISO filter class letter (0, 60, 180, 600 or 1000)");
}

}  // namespace thorlx::signal
