#include "thorlx/calibrate/calibration_parameter.h"

#include <cmath>
#include <set>
#include <sstream>

#include "thorlx/error.h"

namespace thorlx::calibrate {

std::vector<CalibrationParameter> makeParameters(const ModelDescription& model, const std::vector<std::string>& paths,
                                                 const std::map<std::string, std::pair<double, double>>& bounds,
                                                 const std::string& source) {
    std::vector<CalibrationParameter> out;
    std::set<std::string> seen;
    for (const std::string& name : paths) {
        if (name.empty()) throw Error(source + ": an empty parameter path (expected element.param)");
        if (!seen.insert(name).second) throw Error(source + ": '" + name + "' is named twice");
        const Parameter* p = nullptr;
        try {
            p = &model.parameterByPath(name);
        } catch (const Error&) {
            std::string list;
            for (const std::string& q : model.parameterPaths()) list += (list.empty() ? "" : ", ") + q;
            throw Error(source + ": unknown parameter '" + name + "' in " + model.file + " (the file has: " + list + ")");
        }
        CalibrationParameter c;
        c.path = name;
        c.start = p->value;
        c.unit = p->dimension;
        auto b = bounds.find(name);
        if (b != bounds.end()) {
            c.lower = b->second.first;
            c.upper = b->second.second;
        } else if (c.start > 0) {
            c.lower = c.start / 2;
            c.upper = c.start * 2;
        } else if (c.start < 0) {
            c.lower = c.start * 2;
            c.upper = c.start / 2;
        } else {
            throw Error(source + ": '" + name + "' starts at 0 in " + model.file +
                        "; give its bounds (--bounds " + name + "=LOWER:UPPER, SI) so it can be scaled");
        }
        if (!(c.lower < c.upper) || !(c.start >= c.lower && c.start <= c.upper)) {
            std::ostringstream os;
            os.precision(10);
            os << "--bounds: the bounds [" << c.lower << ", " << c.upper << "] of '" << name
               << "' must be increasing and contain its start value " << c.start << " (" << c.unit << ")";
            throw Error(os.str());
        }
        c.scale = c.start != 0 ? std::abs(c.start) : (c.upper - c.lower);
        out.push_back(c);
    }
    if (out.empty()) throw Error(source + ": name at least one parameter (element.param)");
    for (const auto& kv : bounds)
        if (!seen.count(kv.first)) throw Error("--bounds: '" + kv.first + "' is not among --params");
    return out;
}

}  // namespace thorlx::calibrate
