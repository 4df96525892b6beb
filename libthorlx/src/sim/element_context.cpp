#include "sim/element_context.h"

#include <algorithm>
#include <sstream>

#include "thorlx/error.h"

namespace thorlx::sim {

using namespace SimTK;

namespace {

std::string names(const std::vector<ElementParameterSpec>& ps) {
    std::string s;
    for (const auto& p : ps) s += (s.empty() ? "" : ", ") + p.name;
    return s;
}

}  // namespace

void LegElementContext::checkDeclaration(const ElementType& type) const {
    const std::vector<ElementParameterSpec> params = type.parameters_of ? type.parameters_of(*this) : type.parameters;
    for (const auto& kv : fe_.params) {
        auto it = std::find_if(params.begin(), params.end(), [&](const ElementParameterSpec& p) { return kv.first == p.name; });
        if (it == params.end())
            fail("unknown parameter '" + kv.first + "' (line " + std::to_string(kv.second.line) + "); expected: " + names(params));
        if (kv.second.dimension != it->dimension)
            fail("parameter '" + kv.first + "' (line " + std::to_string(kv.second.line) + "): unit '" + kv.second.unit +
                 "' is not a unit of " + it->dimension);
    }
    for (const ElementParameterSpec& p : params)
        if (!fe_.params.count(p.name)) fail("missing parameter '" + p.name + "' [" + p.dimension + "]");
    const auto& curves = type.curves;
    for (const auto& kv : fe_.curves)
        if (std::find(curves.begin(), curves.end(), kv.first) == curves.end()) fail("unknown curve '" + kv.first + "'");
    for (const std::string& c : curves)
        if (!fe_.curves.count(c)) fail("missing curve '" + c + "'");
    const auto& refs = type.attributes;
    for (const auto& kv : fe_.refs)
        if (std::find(refs.begin(), refs.end(), kv.first) == refs.end()) fail("unknown attribute '" + kv.first + "'");
    for (const std::string& r : refs)
        if (!fe_.refs.count(r)) fail("missing attribute '" + r + "'");
    if ((type.reading || type.sensor_law) && std::find(refs.begin(), refs.end(), "quantity") == refs.end())
        fail("the element type '" + type.type + "' acts on a reading and must declare the attribute 'quantity'");
}

double LegElementContext::parameter(const std::string& name, double lo, double hi) const {
    auto it = fe_.params.find(name);
    if (it == fe_.params.end()) fail("parameter '" + name + "' was asked for, but the element type does not declare it");
    const Parameter& p = it->second;
    if (!(p.value >= lo && p.value <= hi)) {
        std::ostringstream os;
        os << "parameter '" << name << "' (line " << p.line << ") = ";
        if (p.source == "override")  // the value set on top of the file's, as it was set
            os << p.value << " " << p.dimension << " (an override; the file has " << p.file_value << " " << p.unit << ")";
        else
            os << p.file_value << " " << p.unit;
        os << " is outside its valid range [" << lo << ", " << hi << "] (SI)";
        fail(os.str());
    }
    return p.value;
}

TabulatedCurve LegElementContext::curve(const std::string& name) const {
    if (!fe_.curves.count(name)) fail("curve '" + name + "' was asked for, but the element type does not declare it");
    const CurveTable& c = fe_.curve(name);
    return TabulatedCurve(c.x, c.y);
}

const JointDescription& LegElementContext::joint(const std::string& attribute) const {
    const std::string& name = fe_.ref(attribute);
    const JointDescription* j = leg_.model.findJoint(name);
    if (!j) fail("joint '" + name + "' does not exist");
    if (j->type == JointType::Fixed) fail("joint '" + name + "' is fixed: it has no coordinate to act on");
    return *j;
}

const MobilizedBody* LegElementContext::jointBody(const std::string& attribute) const {
    auto it = leg_.moving_joints.find(joint(attribute).name);
    return it == leg_.moving_joints.end() ? nullptr : &leg_.matter.getMobilizedBody(it->second.body);  // null: locked
}

const MobilizedBody& LegElementContext::siteBody(const std::string& attribute, Transform& X_BS) const {
    const std::string& name = fe_.ref(attribute);
    try {
        return leg_.siteOn(name, X_BS);
    } catch (const Error& e) {
        std::string why = e.what();  // drop the model file's name: fail() puts it in front
        const std::string file = leg_.model.file + ": ";
        if (why.compare(0, file.size(), file) == 0) why.erase(0, file.size());
        fail("attribute '" + attribute + "': " + why);
    }
}

const MobilizedBody& LegElementContext::rootBody() const { return leg_.matter.getMobilizedBody(leg_.knee_mount); }

const MobilizedBody* LegElementContext::attachedBody() const {
    const auto it = leg_.attached_bodies.find(fe_.name);
    return it == leg_.attached_bodies.end() ? nullptr : &leg_.matter.getMobilizedBody(it->second);
}

const MobilizedBody* LegElementContext::impactorBody() const {
    return leg_.impactor.isValid() ? &leg_.matter.getMobilizedBody(leg_.impactor) : nullptr;
}

const ForceElement* LegElementContext::builtElement(const std::string& name) const {
    for (const ForceElement* e : leg_.elements)
        if (e->name() == name) return e;
    return nullptr;
}

}  // namespace thorlx::sim
