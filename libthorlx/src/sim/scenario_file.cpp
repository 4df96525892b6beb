// Reading scenario files (JSON). Every object's keys are checked against the
// fields it may hold; units sit in the key names (speed_m_s) or, for joint
// positions and parameter overrides, in a "unit" field read with the model
// file's unit table.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/parameter_units.h"
#include "io/json_text.h"
#include "thorlx/error.h"
#include "thorlx/channel_table.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

namespace thorlx {

using nlohmann::json;

namespace {

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw Error(file_ + ": field '" + field + "': " + what);
    }
    void keys(const json& obj, const std::string& field, std::initializer_list<const char*> allowed) const {
        if (!obj.is_object()) {
            if (field.empty()) throw Error(file_ + ": expected a JSON object at the top level, got " + obj.type_name());
            fail(field, "expected an object");
        }
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            bool ok = false;
            for (const char* a : allowed) ok = ok || it.key() == a;
            if (!ok) {
                std::string list;
                for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
                fail(join(field, it.key()), "unknown field (expected one of: " + list + ")");
            }
        }
    }
    static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
    double number(const json& v, const std::string& field) const {
        if (!v.is_number()) fail(field, "expected a number, got " + v.dump());
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(field, "expected a finite number");
        return d;
    }
    /// A number within the physical range of a test-lab set-up [lo, hi] (in the
    /// field's unit), `what` saying why the range is what it is.
    double within(const json& v, const std::string& field, double lo, double hi, const char* what) const {
        const double d = number(v, field);
        if (!(d >= lo && d <= hi)) {
            std::ostringstream os;
            os << "must lie in [" << lo << ", " << hi << "] (" << what << "), got " << v.dump();
            fail(field, os.str());
        }
        return d;
    }
    double positive(const json& v, const std::string& field) const {
        const double d = number(v, field);
        if (!(d > 0)) fail(field, "must be positive, got " + v.dump());
        return d;
    }
    std::string string(const json& v, const std::string& field) const {
        if (!v.is_string()) fail(field, "expected a string, got " + v.dump());
        return v.get<std::string>();
    }
    bool boolean(const json& v, const std::string& field) const {
        if (!v.is_boolean()) fail(field, "expected true or false, got " + v.dump());
        return v.get<bool>();
    }
    SimTK::Vec3 vec3(const json& v, const std::string& field) const {
        if (!v.is_array() || v.size() != 3) fail(field, "expected an array of three numbers");
        return SimTK::Vec3(number(v[0], field), number(v[1], field), number(v[2], field));
    }
    std::vector<double> numbers(const json& v, const std::string& field) const {
        if (!v.is_array()) fail(field, "expected an array of numbers");
        std::vector<double> out;
        for (const auto& x : v) out.push_back(number(x, field));
        return out;
    }
    double withUnit(const json& obj, const std::string& field, const char* key, std::string* dimension = nullptr) const {
        if (!obj.contains(key)) fail(field, std::string("missing field '") + key + "'");
        const double v = number(obj.at(key), join(field, key));
        if (!obj.contains("unit")) fail(field, "missing field 'unit'");
        const std::string u = string(obj.at("unit"), join(field, "unit"));
        model::SiUnit si;
        if (!model::lookupUnit(u, si))
            fail(join(field, "unit"), "unknown unit '" + u + "' (accepted: " + model::acceptedUnitsFor("") + ")");
        if (dimension) *dimension = si.dimension;
        return v * si.factor;
    }

private:
    std::string file_;
};

}  // namespace

std::string findScenarioFile(const std::string& arg) {
    namespace fs = std::filesystem;
    if (fs::is_regular_file(arg)) return arg;
    const fs::path bundled_dir = fs::path(dataRoot()) / "data" / "scenarios";
    const bool bare = !arg.empty() && arg.find('/') == std::string::npos;
    if (bare) {
        const fs::path p = bundled_dir / (fs::path(arg).extension() == ".json" ? arg : arg + ".json");
        if (fs::is_regular_file(p)) return p.string();
    }
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(bundled_dir, ec))
        if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error(arg + ": no such scenario file" +
                (bare ? ", and no bundled scenario of that name (bundled: " + (list.empty() ? "none found in " + bundled_dir.string() : list) + ")"
                      : std::string()));
}

Scenario readScenarioFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open scenario file");
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    const json j = io::parseJsonText(text, path);
    Reader r(path);
    r.keys(j, "", {"name", "description", "model", "options", "joints", "parameters", "impactor", "applied_moment",
                   "gravity_m_s2", "dissipation", "duration_s", "output_rate_hz", "solver", "knee_motion"});
    Scenario sc;
    sc.file = path;
    for (const char* req : {"name", "model", "duration_s"})
        if (!j.contains(req)) r.fail(req, "missing (required)");
    sc.name = r.string(j["name"], "name");
    if (j.contains("description")) sc.description = r.string(j["description"], "description");
    std::filesystem::path model = r.string(j["model"], "model");
    if (model.is_relative()) model = std::filesystem::path(path).parent_path() / model;
    sc.model_file = model.lexically_normal().string();
    if (!std::filesystem::is_regular_file(sc.model_file))
        r.fail("model", "model file '" + sc.model_file + "' does not exist");
    sc.duration = r.positive(j["duration_s"], "duration_s");
    r.within(j["duration_s"], "duration_s", 0, 60, "an impact test lasts milliseconds to seconds");
    if (j.contains("output_rate_hz")) {
        sc.output_rate = r.positive(j["output_rate_hz"], "output_rate_hz");
        r.within(j["output_rate_hz"], "output_rate_hz", 0, kMaxOutputRate, "SAE J211 channels are sampled at up to about 100 kHz");
    }
    if (j.contains("dissipation")) sc.leg.dissipation = r.boolean(j["dissipation"], "dissipation");
    if (j.contains("gravity_m_s2")) {
        sc.leg.gravity = r.vec3(j["gravity_m_s2"], "gravity_m_s2");
        if (!(sc.leg.gravity.norm() <= 1000)) r.fail("gravity_m_s2", "its magnitude must be at most 1000 m/s^2 (100 g: a sled's pulse, not a planet's)");
    }

    if (j.contains("options")) {
        if (!j["options"].is_object()) r.fail("options", "expected an object of option name -> true/false");
        for (auto it = j["options"].begin(); it != j["options"].end(); ++it)
            sc.leg.options[it.key()] = r.boolean(it.value(), "options." + it.key());
    }
    if (j.contains("joints")) {
        const json& js = j["joints"];
        if (!js.is_object()) r.fail("joints", "expected an object keyed by joint name");
        for (auto it = js.begin(); it != js.end(); ++it) {
            const std::string f = "joints." + it.key();
            r.keys(it.value(), f, {"position", "unit", "locked"});
            std::string dim;
            const double q = it.value().contains("position") ? r.withUnit(it.value(), f, "position", &dim) : 0.0;
            if (!dim.empty()) sc.leg.dimensions["joints." + it.key()] = dim;
            const bool locked = it.value().contains("locked") && r.boolean(it.value()["locked"], f + ".locked");
            if (locked) sc.leg.locked_joints[it.key()] = q;
            else sc.leg.joint_positions[it.key()] = q;
        }
    }
    if (j.contains("parameters")) {
        const json& ps = j["parameters"];
        if (!ps.is_object()) r.fail("parameters", "expected an object keyed by parameter path (element.param)");
        for (auto it = ps.begin(); it != ps.end(); ++it) {
            const std::string f = "parameters." + it.key();
            r.keys(it.value(), f, {"value", "unit"});
            std::string dim;
            sc.leg.parameters[it.key()] = r.withUnit(it.value(), f, "value", &dim);
            sc.leg.dimensions["parameters." + it.key()] = dim;
        }
    }
    if (j.contains("impactor")) {
        const json& im = j["impactor"];
        r.keys(im, "impactor", {"mass_kg", "face_diameter_mm", "speed_m_s", "aim_offset_mm", "direction", "initial_gap_mm"});
        for (const char* req : {"mass_kg", "face_diameter_mm", "speed_m_s"})
            if (!im.contains(req)) r.fail(std::string("impactor.") + req, "missing (required)");
        ImpactorSpec sp;
        sp.mass = r.positive(im["mass_kg"], "impactor.mass_kg");
        r.within(im["mass_kg"], "impactor.mass_kg", 0, 1000, "a pendulum or linear impactor of up to a tonne");
        sp.face_diameter = r.positive(im["face_diameter_mm"], "impactor.face_diameter_mm") * 1e-3;
        r.within(im["face_diameter_mm"], "impactor.face_diameter_mm", 0, 1000, "a face up to a metre across");
        sp.speed = r.within(im["speed_m_s"], "impactor.speed_m_s", -50, 50, "impact speeds of crash tests are up to about 20 m/s");
        if (im.contains("aim_offset_mm")) {
            sp.aim_offset = r.vec3(im["aim_offset_mm"], "impactor.aim_offset_mm") * 1e-3;
            if (!(sp.aim_offset.norm() <= 0.5)) r.fail("impactor.aim_offset_mm", "must be within 500 mm of the ankle centre");
        }
        if (im.contains("direction")) {
            const SimTK::Vec3 d = r.vec3(im["direction"], "impactor.direction");
            if (d.norm() < 1e-12) r.fail("impactor.direction", "must not be zero");
            sp.direction = SimTK::UnitVec3(d);
        }
        if (im.contains("initial_gap_mm"))
            sp.initial_gap = r.within(im["initial_gap_mm"], "impactor.initial_gap_mm", 0, 1000,
                                      "the face starts short of the first pad: a negative gap starts it inside the foot") * 1e-3;
        sc.leg.impactor = sp;
    }
    if (j.contains("applied_moment")) {
        const json& am = j["applied_moment"];
        r.keys(am, "applied_moment", {"joint", "time_s", "moment_Nm"});
        AppliedJointMoment a;
        a.joint = r.string(am.value("joint", json()), "applied_moment.joint");
        a.time = r.numbers(am.value("time_s", json()), "applied_moment.time_s");
        a.moment = r.numbers(am.value("moment_Nm", json()), "applied_moment.moment_Nm");
        if (a.time.size() != a.moment.size() || a.time.size() < 2)
            r.fail("applied_moment", "time_s and moment_Nm need the same number (>= 2) of points");
        sc.leg.applied_moments.push_back(a);
    }
    if (j.contains("knee_motion")) {
        const json& km = j["knee_motion"];
        r.keys(km, "knee_motion", {"time_s", "displacement_mm"});
        KneeMotion m;
        m.time = r.numbers(km.value("time_s", json()), "knee_motion.time_s");
        const json& d = km.value("displacement_mm", json());
        if (!d.is_array()) r.fail("knee_motion.displacement_mm", "expected an array of [x, y, z] points");
        for (std::size_t i = 0; i < d.size(); ++i)
            m.displacement.push_back(r.vec3(d[i], "knee_motion.displacement_mm[" + std::to_string(i) + "]") * 1e-3);
        if (m.time.size() != m.displacement.size() || m.time.size() < 2)
            r.fail("knee_motion", "time_s and displacement_mm need the same number (>= 2) of points");
        for (std::size_t i = 1; i < m.time.size(); ++i)
            if (!(m.time[i] > m.time[i - 1])) r.fail("knee_motion.time_s", "times must increase strictly");
        sc.leg.knee_motion = m;
    }
    if (j.contains("solver")) {
        const json& so = j["solver"];
        r.keys(so, "solver", {"integrator", "accuracy", "fixed_step_s", "max_step_s", "dense_output", "dense_samples",
                              "max_steps", "min_step_s", "wall_limit_s"});
        if (so.contains("integrator")) sc.solver.integrator = r.string(so["integrator"], "solver.integrator");
        if (so.contains("accuracy")) sc.solver.accuracy = r.number(so["accuracy"], "solver.accuracy");
        if (so.contains("fixed_step_s")) sc.solver.fixed_step = r.number(so["fixed_step_s"], "solver.fixed_step_s");
        if (so.contains("max_step_s")) sc.solver.max_step = r.number(so["max_step_s"], "solver.max_step_s");
        if (so.contains("dense_output")) sc.solver.dense_output = r.boolean(so["dense_output"], "solver.dense_output");
        if (so.contains("dense_samples")) {
            const std::string v = r.string(so["dense_samples"], "solver.dense_samples");
            try {
                sc.solver.dense_samples = SolverOptions::parseDenseSamples(v);
            } catch (const Error&) {
                r.fail("solver.dense_samples", "expected \"step_ends\" or \"state\", got \"" + v + "\"");
            }
        }
        if (so.contains("max_steps")) {
            const double v = r.number(so["max_steps"], "solver.max_steps");
            if (!(v >= 0 && v <= 1e15 && v == std::floor(v)))
                r.fail("solver.max_steps", "must be a whole number >= 0 (0: no limit), got " + so["max_steps"].dump());
            sc.solver.max_steps = long(v);
        }
        if (so.contains("min_step_s")) sc.solver.min_step = r.number(so["min_step_s"], "solver.min_step_s");
        if (so.contains("wall_limit_s")) sc.solver.wall_limit = r.number(so["wall_limit_s"], "solver.wall_limit_s");
        const std::string why = sc.solver.validate();
        if (!why.empty()) throw Error(path + ": " + why);
    }
    return sc;
}

}  // namespace thorlx
