#include "thorlx/compare/processed_curves.h"

#include <filesystem>
#include <system_error>

#include "thorlx/compare/plain_csv.h"
#include "thorlx/error.h"

namespace fs = std::filesystem;

namespace thorlx::compare {
namespace {

// Test names come from scenario files: keep them to safe file-name characters.
std::string safeName(const std::string& s) {
    std::string out;
    for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
    return out.empty() || out == "." || out == ".." ? "_" : out;
}

}  // namespace

void writeProcessedCurves(const Comparison& c, const std::string& dir) {
    for (const CrashTestComparison& t : c.tests) {
        const fs::path tdir = fs::path(dir) / safeName(t.test);
        std::error_code ec;
        fs::create_directories(tdir, ec);
        if (ec) throw Error("cannot create folder '" + tdir.string() + "' for processed curves: " + ec.message());
        for (const ChannelComparison& ch : t.channels) {
            PlainCsv csv;
            csv.names = {"time", "test", "sim"};
            csv.units = {"s", ch.unit, ch.unit};
            csv.time.resize(ch.test.size());
            for (std::size_t i = 0; i < csv.time.size(); ++i) csv.time[i] = ch.t0 + static_cast<double>(i) * ch.dt;
            csv.columns = {ch.test, ch.sim};
            writePlainCsv(csv, (tdir / (safeName(ch.iso_code) + ".csv")).string());
        }
    }
}

}  // namespace thorlx::compare
