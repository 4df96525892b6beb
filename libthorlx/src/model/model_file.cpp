// Reading a model file: the URDF part through urdfdom, the thorlx extension and
// all line numbers through TinyXML (urdfdom reports no lines). Validation happens
// here for everything generic (tree, masses, units, curves); each force element
// checks its own parameter set when it is built.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <queue>
#include <set>
#include <sstream>

#define TIXML_USE_STL
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>


#include "model/parameter_units.h"
#include "thorlx/error.h"
#include "thorlx/model_description.h"

namespace thorlx {
namespace {

const char* kNs = "thorlx:";

class FileContext {
public:
    explicit FileContext(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const TiXmlElement* e, const std::string& what) const {
        std::ostringstream os;
        os << file_;
        if (e) os << ":" << e->Row() << ": element <" << e->Value() << ">";
        const char* name = e ? e->Attribute("name") : nullptr;
        if (name) os << " '" << name << "'";
        os << ": " << what;
        throw Error(os.str());
    }
    const std::string& file() const { return file_; }

    std::string attr(const TiXmlElement* e, const char* a) const {
        const char* v = e->Attribute(a);
        if (!v) fail(e, std::string("missing attribute '") + a + "'");
        return v;
    }
    std::string attrOr(const TiXmlElement* e, const char* a, const std::string& def) const {
        const char* v = e->Attribute(a);
        return v ? std::string(v) : def;
    }
    double number(const TiXmlElement* e, const char* a, const std::string& text) const {
        char* end = nullptr;
        double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v))
            fail(e, std::string("attribute '") + a + "': expected a finite number, got '" + text + "'");
        return v;
    }
    SimTK::Vec3 vec3(const TiXmlElement* e, const char* a, const std::string& text) const {
        std::istringstream is(text);
        SimTK::Vec3 v;
        std::string extra;
        if (!(is >> v[0] >> v[1] >> v[2]) || (is >> extra))
            fail(e, std::string("attribute '") + a + "': expected three numbers, got '" + text + "'");
        return v;
    }
    model::SiUnit unit(const TiXmlElement* e, const char* a, const std::string& dimension = "") const {
        const std::string u = attr(e, a);
        model::SiUnit si;
        if (!model::lookupUnit(u, si))
            fail(e, std::string("attribute '") + a + "': unknown unit '" + u + "' (accepted: " +
                        model::acceptedUnitsFor(dimension) + ")");
        if (!dimension.empty() && si.dimension != dimension)
            fail(e, std::string("attribute '") + a + "': unit '" + u + "' is not a unit of " + dimension +
                        " (accepted: " + model::acceptedUnitsFor(dimension) + ")");
        return si;
    }
    void onlyAttributes(const TiXmlElement* e, std::initializer_list<const char*> allowed) const {
        for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
            const std::string n = a->Name();
            if (std::none_of(allowed.begin(), allowed.end(), [&](const char* s) { return n == s; })) {
                std::string list;
                for (const char* s : allowed) list += std::string(list.empty() ? "" : ", ") + s;
                fail(e, "unknown attribute '" + n + "' (expected one of: " + list + ")");
            }
        }
    }

private:
    std::string file_;
};

bool isThorlx(const TiXmlElement* e) { return std::string(e->Value()).rfind(kNs, 0) == 0; }
std::string localName(const TiXmlElement* e) { return std::string(e->Value()).substr(std::strlen(kNs)); }

Parameter readParameter(const FileContext& f, const TiXmlElement* e) {
    f.onlyAttributes(e, {"name", "value", "unit", "source", "sigma"});
    Parameter p;
    p.name = f.attr(e, "name");
    p.file_value = f.number(e, "value", f.attr(e, "value"));
    p.unit = f.attr(e, "unit");
    const model::SiUnit si = f.unit(e, "unit");
    p.value = p.file_value * si.factor;
    p.dimension = si.dimension;
    p.source = f.attr(e, "source");
    if (p.source.empty()) f.fail(e, "attribute 'source' is empty: say where the value came from");
    if (e->Attribute("sigma")) {
        const double s = f.number(e, "sigma", f.attr(e, "sigma"));
        if (!(s > 0)) f.fail(e, "attribute 'sigma' = " + f.attr(e, "sigma") + ": a standard deviation, expected > 0 (in the value's unit, " + p.unit + ")");
        p.sigma = s * std::fabs(si.factor);
    }
    p.line = e->Row();
    return p;
}

CurveTable readCurve(const FileContext& f, const TiXmlElement* e, const std::string& owner) {
    f.onlyAttributes(e, {"name", "x_unit", "y_unit", "source"});
    CurveTable c;
    c.name = f.attr(e, "name");
    c.x_unit = f.attr(e, "x_unit");
    c.y_unit = f.attr(e, "y_unit");
    c.source = f.attr(e, "source");
    c.line = e->Row();
    const double fx = f.unit(e, "x_unit").factor, fy = f.unit(e, "y_unit").factor;
    for (const TiXmlElement* p = e->FirstChildElement(); p; p = p->NextSiblingElement()) {
        if (std::string(p->Value()) != "thorlx:point")
            f.fail(p, "unknown element inside <thorlx:curve> (expected <thorlx:point x=.. y=..>)");
        f.onlyAttributes(p, {"x", "y"});
        const double x = f.number(p, "x", f.attr(p, "x")) * fx;
        const double y = f.number(p, "y", f.attr(p, "y")) * fy;
        if (!c.x.empty() && !(x > c.x.back()))
            f.fail(p, "curve '" + c.name + "' of " + owner +
                          " is not monotonic: x must increase strictly from point to point");
        c.x.push_back(x);
        c.y.push_back(y);
    }
    if (c.x.size() < 2) f.fail(e, "curve '" + c.name + "' of " + owner + " needs at least two points");
    return c;
}

Site readSite(const FileContext& f, const TiXmlElement* e) {
    f.onlyAttributes(e, {"name", "link", "xyz", "rpy", "unit", "source"});
    Site s;
    s.name = f.attr(e, "name");
    s.link = f.attr(e, "link");
    s.p_LS = f.vec3(e, "xyz", f.attr(e, "xyz")) * f.unit(e, "unit", "m").factor;
    const SimTK::Vec3 rpy = f.vec3(e, "rpy", f.attrOr(e, "rpy", "0 0 0")) * (M_PI / 180.0);
    s.R_LS = SimTK::Rotation(SimTK::BodyRotationSequence, rpy[2], SimTK::ZAxis, rpy[1], SimTK::YAxis,
                             rpy[0], SimTK::XAxis);
    s.source = f.attr(e, "source");
    s.line = e->Row();
    return s;
}

ForceElementDescription readForce(const FileContext& f, const TiXmlElement* e) {
    ForceElementDescription fe;
    fe.type = f.attr(e, "type");
    fe.name = f.attr(e, "name");
    fe.line = e->Row();
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
        const std::string n = a->Name();
        if (n == "type" || n == "name") continue;
        if (n == "enabled") {
            const std::string v = a->Value();
            if (v != "true" && v != "false") f.fail(e, "attribute 'enabled': expected true or false, got '" + v + "'");
            fe.enabled = v == "true";
            continue;
        }
        fe.refs[n] = a->Value();  // joint=, site=, link= ...: checked by the element's builder
    }
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        const std::string v = c->Value();
        if (v == "thorlx:param") {
            Parameter p = readParameter(f, c);
            if (fe.params.count(p.name)) f.fail(c, "parameter '" + p.name + "' given twice");
            fe.params[p.name] = p;
        } else if (v == "thorlx:curve") {
            CurveTable t = readCurve(f, c, "force element '" + fe.name + "'");
            if (fe.curves.count(t.name)) f.fail(c, "curve '" + t.name + "' given twice");
            fe.curves[t.name] = t;
        } else {
            f.fail(c, "unknown element inside <thorlx:force> (expected <thorlx:param> or <thorlx:curve>)");
        }
    }
    return fe;
}

// A candidate effect for a diagnosis; its strength is checked against the
// parameters once the whole file is read.
CandidateDescription readCandidate(const FileContext& f, const TiXmlElement* e) {
    f.onlyAttributes(e, {"name", "strength", "probe", "lower", "upper", "unit", "kind", "where", "description",
                         "option", "lookalikes"});
    CandidateDescription c;
    c.name = f.attr(e, "name");
    c.strength = f.attr(e, "strength");
    const model::SiUnit si = f.unit(e, "unit");
    c.probe = f.number(e, "probe", f.attr(e, "probe")) * si.factor;
    c.lower = f.number(e, "lower", f.attr(e, "lower")) * si.factor;
    c.upper = f.number(e, "upper", f.attr(e, "upper")) * si.factor;
    c.dimension = si.dimension;
    if (!(c.lower <= 0 && 0 <= c.upper && c.lower < c.upper))
        f.fail(e, "attributes 'lower' and 'upper' must bracket zero (the base model), lower < upper");
    if (c.probe == 0 || c.probe < c.lower || c.probe > c.upper)
        f.fail(e, "attribute 'probe' must be a non-zero strength within [lower, upper]");
    c.kind = f.attr(e, "kind");
    static const char* kinds[] = {"stiffness", "damping", "friction", "hysteresis", "inertia", "offset", "gain"};
    if (std::none_of(std::begin(kinds), std::end(kinds), [&](const char* k) { return c.kind == k; }))
        f.fail(e, "attribute 'kind': expected stiffness, damping, friction, hysteresis, inertia, offset or gain, got '" +
                      c.kind + "'");
    c.where = f.attr(e, "where");
    c.description = f.attr(e, "description");
    c.option = f.attrOr(e, "option", "");
    std::istringstream is(f.attrOr(e, "lookalikes", ""));
    for (std::string w; is >> w;) c.lookalikes.push_back(w);
    c.line = e->Row();
    return c;
}

// Line numbers and structural checks for the standard URDF elements, so that
// errors urdfdom would report without a line (or not at all) name the line.
void checkUrdfElement(const FileContext& f, const TiXmlElement* e, std::set<std::string>& links,
                      std::map<std::string, int>& link_lines, std::map<std::string, int>& joint_lines) {
    const std::string v = e->Value();
    if (v == "link") {
        const std::string name = f.attr(e, "name");
        if (!links.insert(name).second) f.fail(e, "duplicate link name");
        link_lines[name] = e->Row();
        if (const TiXmlElement* in = e->FirstChildElement("inertial")) {
            // <inertial>, <mass> and <inertia> have no name: say whose they are.
            const std::string of = "link '" + name + "': ";
            const TiXmlElement* m = in->FirstChildElement("mass");
            if (!m) f.fail(in, of + "missing <mass>");
            const double mass = f.number(m, "value", f.attr(m, "value"));
            if (!(mass > 0)) f.fail(m, of + "mass must be positive (kg), got " + f.attr(m, "value"));
            const TiXmlElement* I = in->FirstChildElement("inertia");
            if (!I) f.fail(in, of + "missing <inertia>");
            for (const char* a : {"ixx", "iyy", "izz"})
                if (!(f.number(I, a, f.attr(I, a)) > 0)) f.fail(I, of + a + " must be positive (kg m^2)");
        } else {
            f.fail(e, "missing <inertial>: every THOR-LX link has a mass");
        }
    } else if (v == "joint") {
        const std::string name = f.attr(e, "name");
        joint_lines[name] = e->Row();
        const std::string type = f.attr(e, "type");
        if (type != "fixed" && type != "revolute" && type != "prismatic")
            f.fail(e, "unknown joint type '" + type + "' (expected fixed, revolute or prismatic)");
        for (const char* pc : {"parent", "child"}) {
            const TiXmlElement* x = e->FirstChildElement(pc);
            if (!x) f.fail(e, std::string("missing <") + pc + ">");
            f.attr(x, "link");
        }
    } else if (v == "material" || v == "transmission" || v == "gazebo") {
        // standard URDF elements libthorlx does not use
    } else {
        f.fail(e, "unknown element (expected link, joint or a thorlx: extension element)");
    }
}

// urdfdom reports problems through console_bridge and may still return a model
// (a value it could not read left at 0, say): collect what it says while it parses.
class CapturedUrdfLog : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
    }
    std::string text_;
};

urdf::ModelInterfaceSharedPtr parseUrdfCapturingErrors(const std::string& xml, std::string& errors) {
    static std::mutex m;  // console_bridge's handler is process-wide
    std::lock_guard<std::mutex> lock(m);
    CapturedUrdfLog log;
    console_bridge::useOutputHandler(&log);
    urdf::ModelInterfaceSharedPtr model;
    try {
        model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
        log.text_ += (log.text_.empty() ? "" : "; ") + std::string(e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    errors = log.text_;
    return model;
}

void checkFinite(const std::string& where, const char* what, double v) {
    if (!std::isfinite(v)) throw Error(where + ": " + what + " is not a finite number");
}

void checkPose(const std::string& where, const urdf::Pose& p) {
    checkFinite(where, "position x", p.position.x);
    checkFinite(where, "position y", p.position.y);
    checkFinite(where, "position z", p.position.z);
    double x, y, z, w;
    p.rotation.getQuaternion(x, y, z, w);
    for (double v : {x, y, z, w}) checkFinite(where, "rotation", v);
}

// A rigid body's mass properties: mass > 0 and a finite inertia that a rigid
// body can have (Simbody's test: triangle inequality, bounded products).
void checkInertial(const std::string& where, const urdf::Inertial& I) {
    checkFinite(where, "mass", I.mass);
    if (!(I.mass > 0)) throw Error(where + ": mass must be positive, got " + std::to_string(I.mass) + " kg");
    checkPose(where + ": <inertial><origin>", I.origin);
    for (double v : {I.ixx, I.iyy, I.izz, I.ixy, I.ixz, I.iyz}) checkFinite(where, "an inertia entry", v);
    const SimTK::SymMat33 S(I.ixx, I.ixy, I.iyy, I.ixz, I.iyz, I.izz);
    if (!SimTK::Inertia::isValidInertiaMatrix(S)) {
        std::ostringstream os;
        os << where << ": the inertia (ixx " << I.ixx << ", iyy " << I.iyy << ", izz " << I.izz << ", ixy " << I.ixy
           << ", ixz " << I.ixz << ", iyz " << I.iyz
           << " kg m^2) is not that of a rigid body (moments >= 0, each at most the sum of the other two, "
              "products bounded by the moments)";
        throw Error(os.str());
    }
}

SimTK::Transform toTransform(const urdf::Pose& p) {
    SimTK::Quaternion q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
    return SimTK::Transform(SimTK::Rotation(q), SimTK::Vec3(p.position.x, p.position.y, p.position.z));
}

}  // namespace

ModelDescription readModelFile(const std::string& path) {
    FileContext f(path);
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open model file");
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string xml = buf.str();

    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error())
        throw Error(path + ":" + std::to_string(doc.ErrorRow()) + ": XML error: " + doc.ErrorDesc());
    const TiXmlElement* robot = doc.RootElement();
    if (!robot || std::string(robot->Value()) != "robot")
        throw Error(path + ": the root element must be <robot>");

    ModelDescription md;
    md.file = path;
    md.robot_name = f.attr(robot, "name");
    std::set<std::string> links;
    std::map<std::string, int> link_lines, joint_lines;
    std::map<std::string, const TiXmlElement*> link_ext;
    std::set<std::string> force_names;
    const TiXmlElement* model_element = nullptr;

    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
        if (!isThorlx(e)) { checkUrdfElement(f, e, links, link_lines, joint_lines); continue; }
        const std::string n = localName(e);
        if (n == "model") {
            if (model_element)
                f.fail(e, "a second <thorlx:model> (the first is at line " + std::to_string(model_element->Row()) +
                              "): a file describes one model");
            model_element = e;
            f.onlyAttributes(e, {"side", "root"});
            md.side = f.attr(e, "side");
            if (md.side != "left" && md.side != "right")
                f.fail(e, "attribute 'side': expected left or right, got '" + md.side + "'");
            md.root_link = f.attr(e, "root");
        } else if (n == "link") {
            f.onlyAttributes(e, {"name", "mass_source", "inertia_source"});
            if (!link_ext.emplace(f.attr(e, "name"), e).second) f.fail(e, "a second <thorlx:link> for this link");
        } else if (n == "site") {
            md.sites.push_back(readSite(f, e));
            if (std::count_if(md.sites.begin(), md.sites.end(), [&](const Site& x) { return x.name == md.sites.back().name; }) > 1)
                f.fail(e, "duplicate site name");
        } else if (n == "load_cell") {
            f.onlyAttributes(e, {"name", "joint"});
            for (const auto& lc : md.load_cells)
                if (lc.name == f.attr(e, "name")) f.fail(e, "duplicate load cell name");
            md.load_cells.push_back({f.attr(e, "name"), f.attr(e, "joint"), e->Row()});
        } else if (n == "option") {
            f.onlyAttributes(e, {"name", "default", "links", "forces", "description"});
            ModelOption o;
            o.name = f.attr(e, "name");
            const std::string d = f.attr(e, "default");
            if (d != "on" && d != "off") f.fail(e, "attribute 'default': expected on or off, got '" + d + "'");
            o.default_on = d == "on";
            auto split = [](const std::string& s) {
                std::vector<std::string> out;
                std::istringstream is(s);
                for (std::string w; is >> w;) out.push_back(w);
                return out;
            };
            o.links = split(f.attrOr(e, "links", ""));
            o.forces = split(f.attrOr(e, "forces", ""));
            o.description = f.attrOr(e, "description", "");
            o.line = e->Row();
            if (md.findOption(o.name)) f.fail(e, "duplicate option name");
            md.options.push_back(o);
        } else if (n == "parameter") {
            Parameter p = readParameter(f, e);
            if (!md.globals.emplace(p.name, p).second) f.fail(e, "duplicate model parameter name");
        } else if (n == "force") {
            ForceElementDescription fe = readForce(f, e);
            if (!force_names.insert(fe.name).second) f.fail(e, "duplicate force element name");
            md.forces.push_back(fe);
        } else if (n == "plugin") {
            f.onlyAttributes(e, {"name", "library", "source"});
            EffectPluginReference pr{f.attr(e, "name"), f.attr(e, "library"), f.attr(e, "source"), e->Row()};
            if (pr.library.empty()) f.fail(e, "attribute 'library' is empty: give a path or a library name");
            for (const auto& other : md.effect_plugins)
                if (other.name == pr.name) f.fail(e, "duplicate plugin name");
            md.effect_plugins.push_back(pr);
        } else if (n == "candidate") {
            md.candidates.push_back(readCandidate(f, e));
            for (std::size_t i = 0; i + 1 < md.candidates.size(); ++i)
                if (md.candidates[i].name == md.candidates.back().name) f.fail(e, "duplicate candidate name");
        } else {
            f.fail(e, "unknown extension element (expected thorlx:model, thorlx:link, thorlx:site, "
                      "thorlx:load_cell, thorlx:option, thorlx:parameter, thorlx:force, thorlx:plugin or "
                      "thorlx:candidate)");
        }
    }
    if (md.side.empty()) f.fail(robot, "missing <thorlx:model side=.. root=..>");
    // Every joint names links that exist, each link has one parent (urdfdom
    // would say so only on the console, without a line).
    std::map<std::string, std::string> parent_joint;
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
        for (const char* pc : {"parent", "child"}) {
            const std::string l = f.attr(e->FirstChildElement(pc), "link");
            if (!links.count(l)) f.fail(e, std::string(pc) + " link '" + l + "' does not exist");
        }
        const std::string child = f.attr(e->FirstChildElement("child"), "link");
        if (!parent_joint.emplace(child, f.attr(e, "name")).second)
            f.fail(e, "link '" + child + "' is already the child of joint '" + parent_joint[child] +
                          "' (a link has one parent)");
    }

    // The standard part, through urdfdom. Our checks above already caught what it
    // would reject silently; a remaining failure is reported as such.
    std::string urdf_errors;
    urdf::ModelInterfaceSharedPtr urdf = parseUrdfCapturingErrors(xml, urdf_errors);
    if (!urdf || !urdf_errors.empty())
        throw Error(path + ": urdfdom " + (urdf ? "reported" : "rejected the URDF part with") + ": " +
                    (urdf_errors.empty() ? "(no message)" : urdf_errors));

    for (const auto& kv : urdf->links_) {
        const urdf::Link& l = *kv.second;
        LinkDescription ld;
        ld.name = l.name;
        ld.line = link_lines[l.name];
        if (!l.inertial)
            throw Error(path + ":" + std::to_string(ld.line) + ": link '" + l.name + "': missing <inertial> (every body has a mass)");
        const urdf::Inertial& I = *l.inertial;
        checkInertial(path + ":" + std::to_string(ld.line) + ": link '" + l.name + "'", I);
        ld.mass = I.mass;
        ld.com = SimTK::Vec3(I.origin.position.x, I.origin.position.y, I.origin.position.z);
        SimTK::Mat33 Ic(I.ixx, I.ixy, I.ixz, I.ixy, I.iyy, I.iyz, I.ixz, I.iyz, I.izz);
        const SimTK::Rotation R = toTransform(I.origin).R();
        ld.inertia = R * Ic * ~R;  // URDF gives inertia in the inertial frame; we keep link axes
        auto ext = link_ext.find(l.name);
        if (ext == link_ext.end())
            throw Error(path + ":" + std::to_string(ld.line) + ": link '" + l.name +
                        "': missing <thorlx:link> with the mass breakdown and inertia source");
        const TiXmlElement* x = ext->second;
        ld.mass_source = f.attr(x, "mass_source");
        ld.inertia_source = f.attr(x, "inertia_source");
        double sum = 0;
        for (const TiXmlElement* c = x->FirstChildElement(); c; c = c->NextSiblingElement()) {
            if (std::string(c->Value()) != "thorlx:component")
                f.fail(c, "unknown element inside <thorlx:link> (expected <thorlx:component>)");
            f.onlyAttributes(c, {"name", "mass", "unit", "source"});
            MassComponent mc{f.attr(c, "name"), 0.0, f.attr(c, "source")};
            mc.mass = f.number(c, "mass", f.attr(c, "mass")) * f.unit(c, "unit", "kg").factor;
            if (!(mc.mass > 0)) f.fail(c, "component mass must be positive");
            sum += mc.mass;
            ld.components.push_back(mc);
        }
        if (!ld.components.empty() && std::abs(sum - ld.mass) > 1e-9 * std::max(1.0, ld.mass)) {
            std::ostringstream os;
            os.precision(9);
            os << "link mass " << ld.mass << " kg differs from the sum of its components " << sum << " kg";
            f.fail(x, os.str());
        }
        link_ext.erase(ext);
        md.links.push_back(ld);
    }
    if (!link_ext.empty()) f.fail(link_ext.begin()->second, "names a link that the URDF does not define");

    for (const auto& kv : urdf->joints_) {
        const urdf::Joint& j = *kv.second;
        JointDescription jd;
        jd.name = j.name;
        jd.line = joint_lines[j.name];
        jd.parent = j.parent_link_name;
        jd.child = j.child_link_name;
        checkPose(path + ":" + std::to_string(jd.line) + ": joint '" + j.name + "': <origin>", j.parent_to_joint_origin_transform);
        jd.X_PJ = toTransform(j.parent_to_joint_origin_transform);
        if (j.type == urdf::Joint::FIXED) jd.type = JointType::Fixed;
        else if (j.type == urdf::Joint::REVOLUTE) jd.type = JointType::Revolute;
        else jd.type = JointType::Prismatic;
        if (jd.type != JointType::Fixed) {
            SimTK::Vec3 a(j.axis.x, j.axis.y, j.axis.z);
            if (!(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2])))
                throw Error(path + ":" + std::to_string(jd.line) + ": joint '" + j.name + "': <axis> is not finite");
            if (a.norm() < 1e-12)
                throw Error(path + ":" + std::to_string(jd.line) + ": joint '" + j.name + "': zero axis");
            jd.axis = SimTK::UnitVec3(a);
        }
        md.joints.push_back(jd);
    }
    // Keep file order for links and joints (urdfdom's maps sort by name).
    std::sort(md.links.begin(), md.links.end(), [](auto& a, auto& b) { return a.line < b.line; });
    std::sort(md.joints.begin(), md.joints.end(), [](auto& a, auto& b) { return a.line < b.line; });

    auto where = [&](int line) { return path + ":" + std::to_string(line) + ": "; };
    if (!md.findLink(md.root_link))
        throw Error(path + ": <thorlx:model root='" + md.root_link + "'> names a link that does not exist");
    if (urdf->getRoot()->name != md.root_link)
        throw Error(path + ": <thorlx:model root='" + md.root_link + "'> but the URDF tree's root is '" +
                    urdf->getRoot()->name + "'");
    // Every link hangs from the root (a cycle of joints would leave its links unreachable).
    {
        std::set<std::string> reached{md.root_link};
        std::queue<std::string> todo;
        todo.push(md.root_link);
        while (!todo.empty()) {
            const std::string at = todo.front();
            todo.pop();
            for (const JointDescription& j : md.joints)
                if (j.parent == at && reached.insert(j.child).second) todo.push(j.child);
        }
        for (const LinkDescription& l : md.links)
            if (!reached.count(l.name))
                throw Error(where(l.line) + "link '" + l.name + "' is not connected to the root link '" + md.root_link +
                            "' (its joints form a cycle, or it has no parent joint)");
    }
    for (const Site& s : md.sites)
        if (!md.findLink(s.link))
            throw Error(where(s.line) + "site '" + s.name + "': link '" + s.link + "' does not exist");
    for (const auto& o : md.options) {
        for (const auto& l : o.links)
            if (!md.findLink(l)) throw Error(where(o.line) + "option '" + o.name + "': link '" + l + "' does not exist");
        for (const auto& fn : o.forces)
            if (!md.findForce(fn))
                throw Error(where(o.line) + "option '" + o.name + "': force element '" + fn + "' does not exist");
    }
    for (const auto& c : md.candidates) {
        const Parameter* p = nullptr;
        try {
            p = &md.parameterByPath(c.strength);
        } catch (const Error&) {
            throw Error(where(c.line) + "candidate '" + c.name + "': strength '" + c.strength +
                        "' is not a parameter of this file (expected element.parameter or a model parameter)");
        }
        if (p->value != 0)
            throw Error(where(c.line) + "candidate '" + c.name + "': its strength '" + c.strength + "' is " +
                        std::to_string(p->file_value) + " " + p->unit + " (line " + std::to_string(p->line) +
                        "); a candidate must be zero in the base model");
        if (c.dimension != p->dimension)
            throw Error(where(c.line) + "candidate '" + c.name + "': its unit is not a unit of its strength '" +
                        c.strength + "' [" + p->dimension + "]");
        if (!c.option.empty() && !md.findOption(c.option))
            throw Error(where(c.line) + "candidate '" + c.name + "': option '" + c.option + "' does not exist");
    }
    for (const auto& lc : md.load_cells) {
        const JointDescription* j = md.findJoint(lc.joint);
        if (!j) throw Error(where(lc.line) + "load cell '" + lc.name + "': joint '" + lc.joint + "' does not exist");
        if (j->type != JointType::Fixed)
            throw Error(where(lc.line) + "load cell '" + lc.name + "': joint '" + lc.joint +
                        "' must be fixed (the cell is a weld whose reaction is the measured wrench)");
    }
    return md;
}

// ---- lookups ----------------------------------------------------------------

namespace {
template <class V, class N>
auto* findByName(V& v, const N& name) {
    for (auto& x : v)
        if (x.name == name) return &x;
    return static_cast<decltype(&v[0])>(nullptr);
}
}  // namespace

const LinkDescription* ModelDescription::findLink(const std::string& n) const { return findByName(links, n); }
const JointDescription* ModelDescription::findJoint(const std::string& n) const { return findByName(joints, n); }
JointDescription* ModelDescription::findJoint(const std::string& n) { return findByName(joints, n); }
const ForceElementDescription* ModelDescription::findForce(const std::string& n) const { return findByName(forces, n); }
ForceElementDescription* ModelDescription::findForce(const std::string& n) { return findByName(forces, n); }

const Site& ModelDescription::site(const std::string& n) const {
    if (const Site* s = findByName(sites, n)) return *s;
    throw Error(file + ": site '" + n + "' is not defined (add <thorlx:site name='" + n + "' ...>)");
}

const ModelOption* ModelDescription::findOption(const std::string& n) const { return findByName(options, n); }

const Parameter& ModelDescription::global(const std::string& n) const {
    auto it = globals.find(n);
    if (it == globals.end())
        throw Error(file + ": model parameter '" + n + "' is not defined (add <thorlx:parameter name='" + n + "' ...>)");
    return it->second;
}

Parameter& ModelDescription::parameterByPath(const std::string& path) {
    return const_cast<Parameter&>(static_cast<const ModelDescription&>(*this).parameterByPath(path));
}

ParameterPath ParameterPath::parse(const std::string& path) {
    const auto dot = path.find('.');
    if (dot == std::string::npos) return {"", path};
    return {path.substr(0, dot), path.substr(dot + 1)};
}

const Parameter& ModelDescription::parameterByPath(const std::string& path) const {
    const ParameterPath p = ParameterPath::parse(path);
    if (p.isGlobal()) {
        auto it = globals.find(p.name);
        if (it != globals.end()) return it->second;
    } else if (const ForceElementDescription* fe = findForce(p.element)) {
        auto it = fe->params.find(p.name);
        if (it != fe->params.end()) return it->second;
    }
    throw Error(file + ": no parameter '" + path + "' (parameters are named element.param, e.g. "
                "tibia_compliance_spring.K0; see the model file)");
}

std::vector<std::string> ModelDescription::parameterPaths() const {
    std::vector<std::string> out;
    for (const auto& kv : globals) out.push_back(kv.first);
    for (const auto& fe : forces)
        for (const auto& kv : fe.params) out.push_back(ParameterPath{fe.name, kv.first}.str());
    return out;
}

const Parameter& ForceElementDescription::param(const std::string& p) const {
    auto it = params.find(p);
    if (it == params.end()) throw Error(where() + ": missing <thorlx:param name='" + p + "'>");
    return it->second;
}

const CurveTable& ForceElementDescription::curve(const std::string& c) const {
    auto it = curves.find(c);
    if (it == curves.end()) throw Error(where() + ": missing <thorlx:curve name='" + c + "'>");
    return it->second;
}

const std::string& ForceElementDescription::ref(const std::string& r) const {
    auto it = refs.find(r);
    if (it == refs.end()) throw Error(where() + ": missing attribute '" + r + "'");
    return it->second;
}

std::string ForceElementDescription::where() const {
    return "force element '" + name + "' (type " + type + ", line " + std::to_string(line) + ")";
}

}  // namespace thorlx
