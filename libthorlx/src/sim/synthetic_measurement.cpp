#include "thorlx/synthetic_measurement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "thorlx/error.h"
#include "thorlx/signal/cfc_filter.h"

namespace thorlx {

bool isInstrumentChannel(const Channel& c) {
    const std::string& k = c.iso_code;
    if (k.size() != 16) return false;
    const std::string main = k.substr(2, 4), fine2 = k.substr(8, 2), dim = k.substr(12, 2);
    if (main == "ENRG") return false;                         // energies: model only
    if (fine2 == "JT" || fine2 == "AP" || fine2 == "CO") return false;  // joint readings, applied loads, spring force
    if (main == "ACHI") return dim == "FO";                   // the Achilles load cell
    if (main == "ANKL") return dim == "AN" || (dim == "MO" && fine2 == "00");  // potentiometers; moment from the cell
    if (main == "TIBI") return dim == "FO" || dim == "MO" || dim == "AC" || dim == "DS";
    if (main == "FOOT") return dim == "AC";
    if (main == "IMPA") return dim == "AC";
    return false;
}


ChannelSet synthesizeMeasurement(const ChannelSet& sim, const SyntheticMeasurementOptions& o) {
    if (!(o.noise_fraction >= 0)) throw Error("synthetic measurement: noise_fraction must be >= 0");
    const char letter = signal::cfcClassLetter(o.cfc);
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    // Round-off is not a signal: a channel whose peak is below 1e-6 of the
    // largest peak of its unit (an Achilles force of 1e-13 N in a heel impact)
    // reads exactly zero, as the instrument's own resolution would have it.
    std::map<std::string, double> unit_peak;
    for (const Channel& c : sim.channels)
        for (double v : c.values) unit_peak[c.unit] = std::max(unit_peak[c.unit], std::abs(v));
    ChannelSet out;
    out.test_name = sim.test_name;
    out.t0 = sim.t0;
    out.dt = sim.dt;
    for (const Channel& c : sim.channels) {
        if (!isInstrumentChannel(c)) continue;
        Channel m = c;
        double peak = 0;
        for (double v : c.values) peak = std::max(peak, std::abs(v));
        if (peak <= 1e-6 * unit_peak[c.unit]) {
            std::fill(m.values.begin(), m.values.end(), 0.0);
            peak = 0;
        }
        for (double& v : m.values) v += o.noise_fraction * peak * normal(rng);
        if (o.cfc > 0) m.values = signal::filterCfc(m.values, sim.dt, o.cfc);
        m.iso_code[15] = letter;
        m.cfc = int(o.cfc);
        out.channels.push_back(std::move(m));
    }
    return out;
}

}  // namespace thorlx
