#include "thorlx/compare/totals.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "../io/text.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/error.h"

namespace thorlx::compare {
namespace {

std::string at(const std::string& file, int line) {
    return "file '" + file + "', line " + std::to_string(line);
}

}  // namespace

Weights readWeights(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw Error("file '" + file + "': cannot open weights file for reading (" + std::strerror(err) +
                    "); expected lines 'test weight' or 'test/ISO_CODE weight'");
    }
    Weights w;
    w.file = file;
    std::map<std::string, int> seen;
    std::ostringstream all;
    all << in.rdbuf();
    for (const io::text::TextLine& tl : io::text::splitLines(all.str())) {  // LF, CR LF or a lone CR
        const int number = int(tl.number);
        std::string line = tl.text;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream ss(line);
        std::vector<std::string> f;
        for (std::string s; ss >> s;) f.push_back(s);
        if (f.empty()) continue;
        if (f.size() != 2)
            throw Error(at(file, number) + ": " + std::to_string(f.size()) +
                        " fields; expected 'test weight' or 'test/ISO_CODE weight'");
        WeightEntry e;
        e.line = number;
        const auto slash = f[0].find('/');
        e.test = f[0].substr(0, slash);
        if (slash != std::string::npos) e.channel = f[0].substr(slash + 1);
        if (e.test.empty() || (slash != std::string::npos && e.channel.empty()))
            throw Error(at(file, number) + ": name '" + f[0] + "'; expected 'test' or 'test/ISO_CODE'");
        const char* b = f[1].data();
        const char* end = b + f[1].size();
        if (*b == '+') ++b;
        const auto r = std::from_chars(b, end, e.weight);
        if (r.ec != std::errc() || r.ptr != end || !std::isfinite(e.weight))
            throw Error(at(file, number) + ": weight '" + f[1] + "' of " + f[0] + " is not a finite number");
        if (e.weight < 0)
            throw Error(at(file, number) + ": weight " + f[1] + " of " + f[0] + " is negative; expected >= 0");
        const std::string key = e.test + "/" + matchKey(e.channel);
        if (auto [it, fresh] = seen.emplace(key, number); !fresh)
            throw Error(at(file, number) + ": " + f[0] + " already has a weight (line " + std::to_string(it->second) +
                        "); expected each test and channel once");
        w.entries.push_back(e);
    }
    return w;
}

void applyWeights(Comparison& c, const Weights& w) {
    for (const WeightEntry& e : w.entries) {
        auto t = std::find_if(c.tests.begin(), c.tests.end(), [&](const CrashTestComparison& x) { return x.test == e.test; });
        if (t == c.tests.end()) {
            std::string names;
            for (const auto& x : c.tests) names += " " + x.test;
            throw Error(at(w.file, e.line) + ": test '" + e.test + "' is not in the comparison (tests:" + names + ")");
        }
        if (e.channel.empty()) {
            t->weight = e.weight;
            continue;
        }
        const std::string key = matchKey(e.channel);
        auto ch = std::find_if(t->channels.begin(), t->channels.end(), [&](const ChannelComparison& x) {
            return matchKey(x.iso_code) == key || matchKey(x.sim_code) == key;
        });
        if (ch == t->channels.end())
            throw Error(at(w.file, e.line) + ": test '" + e.test + "' has no rated channel " + e.channel);
        ch->weight = e.weight;
    }
}

void computeTotals(Comparison& c) {
    double sw = 0, si = 0, sc = 0;
    c.ranking.clear();
    for (std::size_t t = 0; t < c.tests.size(); ++t) {
        CrashTestComparison& tc = c.tests[t];
        double w = 0, iso = 0, cora = 0;
        for (std::size_t k = 0; k < tc.channels.size(); ++k) {
            const ChannelComparison& ch = tc.channels[k];
            w += ch.weight;
            iso += ch.weight * ch.iso.overall;
            cora += ch.weight * ch.cora.overall;
            c.ranking.emplace_back(static_cast<int>(t), static_cast<int>(k));
        }
        if (!(w > 0))
            throw Error("test '" + tc.test + "': " +
                        (tc.channels.empty() ? std::string("no rated channel")
                                             : std::string("the channel weights sum to 0")) +
                        "; cannot form its total");
        tc.iso_total = iso / w;
        tc.cora_total = cora / w;
        sw += tc.weight;
        si += tc.weight * tc.iso_total;
        sc += tc.weight * tc.cora_total;
    }
    if (c.tests.empty()) throw Error("comparison: no tests");
    if (!(sw > 0)) throw Error("comparison: the test weights sum to 0; cannot form the overall total");
    c.iso_total = si / sw;
    c.cora_total = sc / sw;
    std::stable_sort(c.ranking.begin(), c.ranking.end(), [&](const auto& a, const auto& b) {
        return c.tests[a.first].channels[a.second].iso.overall < c.tests[b.first].channels[b.second].iso.overall;
    });
}

}  // namespace thorlx::compare
