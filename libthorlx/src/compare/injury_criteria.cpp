#include "thorlx/compare/injury_criteria.h"

#include <cmath>
#include <cstddef>
#include <cstdio>

#include "thorlx/compare/processing.h"
#include "thorlx/error.h"
#include "thorlx/signal/cfc_filter.h"

namespace thorlx::compare {

std::vector<double> tibiaIndex(const std::vector<double>& fz, const std::vector<double>& mx,
                               const std::vector<double>& my, const TibiaIndexLimits& limits) {
    if (fz.size() != mx.size() || fz.size() != my.size())
        throw Error("Tibia Index: Fz, Mx and My need one time base (got " + std::to_string(fz.size()) + ", " +
                    std::to_string(mx.size()) + " and " + std::to_string(my.size()) + " samples)");
    if (!(limits.moment > 0) || !(limits.force > 0))
        throw Error("Tibia Index: the critical moment and force must be positive");
    std::vector<double> ti(fz.size());
    for (std::size_t i = 0; i < fz.size(); ++i) {
        const double compression = fz[i] < 0 ? -fz[i] : 0.0;  // J211: F_Z < 0 in compression
        ti[i] = std::hypot(mx[i], my[i]) / limits.moment + compression / limits.force;
    }
    return ti;
}

std::string tibiaIndexCode(const std::string& side, const std::string& cell, char filter_class) {
    if ((side != "LE" && side != "RI") || (cell != "UP" && cell != "LO"))
        throw Error("Tibia Index code: side must be LE or RI and cell UP or LO, got '" + side + "', '" + cell + "'");
    return "11TIIN" + side + cell + "TH000" + std::string(1, filter_class);
}

namespace {

/// A load cell a Tibia Index is made for, and the code keys (first 15 characters,
/// any filter class) of its Fz, Mx and My.
struct TibiaCell {
    std::string side, cell, label;
    std::string keys[3];
};

/// Every such cell, in channel order (left then right, upper then lower).
const std::vector<TibiaCell>& tibiaCells() {
    static const std::vector<TibiaCell> cells = [] {
        std::vector<TibiaCell> v;
        for (const std::string side : {"LE", "RI"})
            for (const auto& [cell, label] : {std::pair<std::string, std::string>{"UP", "upper"}, {"LO", "lower"}}) {
                const std::string k = "11TIBI" + side + cell + "TH";
                v.push_back({side, cell, label, {k + "FOZ", k + "MOX", k + "MOY"}});
            }
        return v;
    }();
    return cells;
}

/// The first of @p channels whose 16-character code (@p code of it) starts with @p key.
template <class C, class Code>
const C* byKey(const std::vector<C>& channels, const std::string& key, Code code) {
    for (const C& c : channels)
        if (code(c).size() == 16 && code(c).compare(0, 15, key) == 0) return &c;
    return nullptr;
}

}  // namespace

ChannelSet tibiaIndexChannels(const ChannelSet& run, double cfc, const TibiaIndexLimits& limits) {
    ChannelSet out;
    out.test_name = run.test_name;
    out.t0 = run.t0;
    out.dt = run.dt;
    auto code = [](const Channel& c) -> const std::string& { return c.iso_code; };
    for (const TibiaCell& tc : tibiaCells()) {
        const Channel *fz = byKey(run.channels, tc.keys[0], code), *mx = byKey(run.channels, tc.keys[1], code),
                      *my = byKey(run.channels, tc.keys[2], code);
        if (!fz || !mx || !my) continue;
        auto filtered = [&](const Channel* c) { return cfc > 0 ? signal::filterCfc(c->values, run.dt, cfc) : c->values; };
        out.channels.push_back({tibiaIndexCode(tc.side, tc.cell, signal::cfcClassLetter(cfc)),
                                "Tibia Index, " + tc.label + " tibia", "1", tc.label + " load cell", int(cfc),
                                tibiaIndex(filtered(fz), filtered(mx), filtered(my), limits)});
    }
    return out;
}

ChannelSet runTibiaIndex(const ChannelSet& run, std::string& note) {
    note.clear();
    if (run.channels.empty() || signal::cfcSupported(run.dt, 600)) return tibiaIndexChannels(run, 600);
    ChannelSet none;
    none.test_name = run.test_name;
    none.t0 = run.t0;
    none.dt = run.dt;
    for (const TibiaCell& tc : tibiaCells())
        if (byKey(run.channels, tc.keys[0], [](const Channel& c) -> const std::string& { return c.iso_code; })) {
            char rate[64];
            std::snprintf(rate, sizeof rate, "%g ms (%g Hz)", run.dt * 1e3, 1 / run.dt);
            note = std::string("no Tibia Index: the run is sampled every ") + rate +
                   ", too slow for the CFC 600 loads it is defined on (SAE J211: above 2493 Hz); raise output_rate_hz";
            break;
        }
    return none;
}

namespace {

/// @p c's values at times @p t (linear; @p t within c's span).
std::vector<double> interpolated(const Curve& c, const std::vector<double>& t) {
    std::vector<double> out(t.size());
    std::size_t j = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        while (j + 2 < c.t.size() && c.t[j + 1] < t[i]) ++j;
        const double w = (t[i] - c.t[j]) / (c.t[j + 1] - c.t[j]);
        out[i] = c.x[j] + w * (c.x[j + 1] - c.x[j]);
    }
    return out;
}

}  // namespace

ChannelSet measuredTibiaIndexChannels(const MeasurementSet& m, const TibiaIndexLimits& limits) {
    ChannelSet out;
    out.test_name = m.test_name;
    std::vector<double> base;  // the set's time base, once the first cell is in
    auto code = [](const MeasuredChannel& c) -> const std::string& { return c.measured_code; };
    for (const TibiaCell& tc : tibiaCells()) {
        const std::string &side = tc.side, &cell = tc.cell, &label = tc.label;
        const MeasuredChannel* in[3] = {byKey(m.channels, tc.keys[0], code), byKey(m.channels, tc.keys[1], code),
                                        byKey(m.channels, tc.keys[2], code)};
        if (!in[0] || !in[1] || !in[2]) continue;
        int had[3];
        for (int i = 0; i < 3; ++i) had[i] = filterClassFromCode(in[i]->measured_code, in[i]->file);
        if (had[1] != had[0] || had[2] != had[0]) continue;
        // Filter here unless the data are at CFC 600 or coarser already.
        const int cfc = had[0] > 0 && had[0] <= 600 ? had[0] : 600, here = had[0] == cfc ? 0 : cfc;
        Curve c[3];
        for (int i = 0; i < 3; ++i)
            c[i] = filterOnOwnBase({in[i]->time, in[i]->channel.values}, here, in[i]->file + " " + in[i]->measured_code);
        if (base.empty()) {
            double dt = 0;
            if (!isUniform(c[0].t, &dt)) continue;
            base = c[0].t;
            out.t0 = base.front();
            out.dt = dt;
        }
        bool covered = true;
        for (const Curve& x : c) covered = covered && x.t.front() <= base.front() + 1e-12 && x.t.back() >= base.back() - 1e-12;
        if (!covered) continue;
        out.channels.push_back({tibiaIndexCode(side, cell, signal::cfcClassLetter(cfc)), "Tibia Index, " + label + " tibia",
                                "1", label + " load cell", cfc,
                                tibiaIndex(interpolated(c[0], base), interpolated(c[1], base), interpolated(c[2], base), limits)});
    }
    return out;
}

namespace {

struct Extreme {
    double value = 0;
    std::size_t index = 0;
};

enum class Pick { kMax, kMin, kLargestMagnitude };

Extreme extreme(const std::vector<double>& x, Pick pick) {
    Extreme e{x.empty() ? 0.0 : x[0], 0};
    for (std::size_t i = 1; i < x.size(); ++i) {
        const bool better = pick == Pick::kMax ? x[i] > e.value
                            : pick == Pick::kMin ? x[i] < e.value
                                                 : std::abs(x[i]) > std::abs(e.value);
        if (better) e = {x[i], i};
    }
    return e;
}

void setValues(CriterionComparison& c, const std::vector<double>& test, const std::vector<double>& sim, Pick pick,
               double scale, double t0, double dt) {
    const Extreme a = extreme(test, pick), b = extreme(sim, pick);
    c.available = true;
    c.test = scale * a.value;
    c.model = scale * b.value;
    c.test_time = t0 + dt * double(a.index);
    c.model_time = t0 + dt * double(b.index);
    c.error_percent = c.test != 0 ? 100 * (c.model - c.test) / std::abs(c.test) : std::nan("");
    if (c.test == 0) c.note = "the measured value is 0: no relative error";
}

// The pairs for `codes`, or nullptr with c.note naming the first the measurement lacks.
std::vector<const CriterionCurves::Pair*> pairsFor(CriterionComparison& c, const std::vector<std::string>& codes,
                                                   const CriterionCurves& curves) {
    std::vector<const CriterionCurves::Pair*> out;
    for (const std::string& k : codes) {
        c.channels += (c.channels.empty() ? "" : " ") + k;
        c.inputs.push_back(k);
        const CriterionCurves::Pair* p = curves.find ? curves.find(k) : nullptr;
        if (!p && c.note.empty()) c.note = "not available: the comparison has no channel " + k;
        out.push_back(p);
    }
    for (const auto* p : out)
        if (!p) return {};
    c.cfc = out.front()->cfc;
    for (const auto* p : out)
        if (p->cfc != c.cfc) {
            c.note = "not available: its channels were filtered at different classes";
            return {};
        }
    return out;
}

}  // namespace

std::vector<CriterionComparison> injuryCriteria(const CriterionCurves& curves, const std::string& side,
                                                const TibiaIndexLimits& limits) {
    std::vector<CriterionComparison> out;
    // Channel keys: the code without its filter class (channel_matching.h).
    auto key = [&](const std::string& main, const std::string& fine2, const std::string& dim_dir) {
        return "11" + main + side + fine2 + "TH" + dim_dir;
    };
    for (const auto& [cell, label] : {std::pair<std::string, std::string>{"UP", "upper"}, {"LO", "lower"}}) {
        CriterionComparison c;
        c.id = "tibia_index_" + label;
        c.name = "Tibia Index, " + label + " tibia";
        c.unit = "1";
        c.how = "max TI(t) = |M_R/M_Rc| + |F_Z/F_Zc| (F_Z term in compression only); " + limits.source;
        const auto p = pairsFor(c, {key("TIBI", cell, "FOZ"), key("TIBI", cell, "MOX"), key("TIBI", cell, "MOY")}, curves);
        if (!p.empty()) {
            // The span of the grid all three cover.
            double t0 = p[0]->t0, t1 = p[0]->t0 + curves.dt * double(p[0]->test.size() - 1);
            for (const auto* x : p) {
                t0 = std::max(t0, x->t0);
                t1 = std::min(t1, x->t0 + curves.dt * double(x->test.size() - 1));
            }
            const long n = std::lround((t1 - t0) / curves.dt) + 1;
            std::vector<double> test[3], sim[3];
            for (int i = 0; i < 3 && n > 0; ++i) {
                const long a = std::lround((t0 - p[i]->t0) / curves.dt);
                test[i].assign(p[i]->test.begin() + a, p[i]->test.begin() + a + n);
                sim[i].assign(p[i]->sim.begin() + a, p[i]->sim.begin() + a + n);
            }
            setValues(c, tibiaIndex(test[0], test[1], test[2], limits), tibiaIndex(sim[0], sim[1], sim[2], limits),
                      Pick::kMax, 1.0, t0, curves.dt);
            c.channels = tibiaIndexCode(side, cell, signal::cfcClassLetter(c.cfc)) + " from " + c.channels;
        }
        out.push_back(c);
    }
    for (const auto& [cell, label] : {std::pair<std::string, std::string>{"UP", "upper"}, {"LO", "lower"}}) {
        CriterionComparison c;
        c.id = label + "_tibia_fz";
        c.name = "peak compression, " + label + " tibia Fz";
        c.unit = "N";
        c.how = "minimum Fz (J211: compression < 0)";
        const auto p = pairsFor(c, {key("TIBI", cell, "FOZ")}, curves);
        if (!p.empty()) setValues(c, p[0]->test, p[0]->sim, Pick::kMin, 1.0, p[0]->t0, curves.dt);
        out.push_back(c);
    }
    struct Peak {
        const char *id, *name, *unit, *how, *main, *fine2, *dim_dir;
        Pick pick;
        double scale;
    };
    const double deg = 180.0 / M_PI;
    const Peak peaks[] = {
        {"achilles_force", "peak Achilles cable force", "N", "maximum tension", "ACHI", "00", "FOR", Pick::kMax, 1.0},
        {"dorsi_moment", "peak dorsi/plantar moment (-My - Fx H)", "N*m", "largest magnitude, signed", "ANKL", "00", "MOY",
         Pick::kLargestMagnitude, 1.0},
        {"ankle_rotation_x", "peak ankle eversion/inversion rotation", "deg", "largest magnitude, signed", "ANKL", "00",
         "ANX", Pick::kLargestMagnitude, deg},
        {"ankle_rotation_y", "peak ankle dorsi/plantar rotation", "deg", "largest magnitude, signed", "ANKL", "00", "ANY",
         Pick::kLargestMagnitude, deg},
        {"ankle_rotation_z", "peak ankle internal/external rotation", "deg", "largest magnitude, signed", "ANKL", "00",
         "ANZ", Pick::kLargestMagnitude, deg},
    };
    for (const Peak& k : peaks) {
        CriterionComparison c;
        c.id = k.id;
        c.name = k.name;
        c.unit = k.unit;
        c.how = k.how;
        const auto p = pairsFor(c, {key(k.main, k.fine2, k.dim_dir)}, curves);
        if (!p.empty()) setValues(c, p[0]->test, p[0]->sim, k.pick, k.scale, p[0]->t0, curves.dt);
        out.push_back(c);
    }
    return out;
}

}  // namespace thorlx::compare
