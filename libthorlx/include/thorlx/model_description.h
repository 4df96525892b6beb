#pragma once
/// @file model_description.h
/// The THOR-LX model as read from a model file: the URDF tree (links, joints)
/// and the libthorlx extension (parameters with unit and source, sites, load
/// cells, force elements, the mass breakdown). Everything is in SI units here;
/// the file may use other units (N/mm, deg, mm ...), converted on reading.
///
/// Frames: J211 axes everywhere (+X anterior, +Y to the dummy's right, +Z
/// inferior). A link's frame sits at the origin of the joint that carries it
/// (URDF convention). Frame-explicit names follow Simbody: p_LS is the position
/// of point S in frame L, R_PC the orientation of C in P.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <SimTKcommon.h>

namespace thorlx {

/// One scalar parameter of a model element, as written in the file and in SI.
struct Parameter {
    std::string name;        ///< e.g. "K0"
    double value = 0.0;      ///< SI value
    double file_value = 0.0; ///< the number as written in the file
    std::string unit;        ///< the unit as written in the file, e.g. "N/mm"
    std::string dimension;   ///< its canonical SI unit, e.g. "N/m"
    std::string source;      ///< provenance: seed table, public corridor, estimate, fit
    /// Its standard uncertainty, SI (the optional `sigma` attribute, in the value's unit;
    /// 0: none stated): what a validation propagates (validate/validation.h).
    double sigma = 0.0;
    int line = 0;            ///< line in the model file
};

/// A tabulated curve y(x), points strictly increasing in x (SI units).
struct CurveTable {
    std::string name;
    std::vector<double> x, y;
    std::string x_unit, y_unit, source;  ///< as written in the file
    int line = 0;
};

/// A named point (and orientation) fixed on a link.
struct Site {
    std::string name;
    std::string link;
    SimTK::Vec3 p_LS{0};                         ///< position in the link frame, m
    SimTK::Rotation R_LS;                        ///< orientation in the link frame
    std::string source;
    int line = 0;
};

/// One part of a link's mass breakdown (e.g. the report's Table 1 components).
struct MassComponent {
    std::string name;
    double mass = 0.0;   ///< kg
    std::string source;
};

struct LinkDescription {
    std::string name;
    double mass = 0.0;                  ///< kg
    SimTK::Vec3 com{0};                 ///< centre of mass in the link frame, m
    SimTK::Mat33 inertia{0};            ///< about the COM in link axes, kg m^2
    std::vector<MassComponent> components;  ///< breakdown; their sum equals mass
    std::string mass_source, inertia_source;
    int line = 0;
};

enum class JointType { Fixed, Revolute, Prismatic };

struct JointDescription {
    std::string name;
    JointType type = JointType::Fixed;
    std::string parent, child;
    SimTK::Transform X_PJ;    ///< joint frame in the parent link frame (the child frame at q = 0)
    SimTK::UnitVec3 axis{1, 0, 0};  ///< in the joint frame
    int line = 0;
};

/// A tibia load cell: a fixed joint whose reaction is the cell's wrench.
struct LoadCellDescription {
    std::string name;      ///< "upper" or "lower"
    std::string joint;     ///< the fixed joint at the measuring plane
    int line = 0;
};

/// A part of the model a scenario can switch on or off as a whole (e.g. the
/// tibia skin: its link and its force element; the Achilles cable).
struct ModelOption {
    std::string name;
    bool default_on = true;
    std::vector<std::string> links;   ///< leaf links present only when on
    std::vector<std::string> forces;  ///< force elements enabled only when on
    std::string description;
    int line = 0;
};

/// A force element of the extension: its type, parameters, curves and sites.
struct ForceElementDescription {
    std::string type;      ///< e.g. "tibia_compliance_spring"
    std::string name;      ///< unique; parameter paths are "name.param"
    bool enabled = true;
    std::map<std::string, std::string> refs;   ///< joint=..., site=..., link=... attributes
    std::map<std::string, Parameter> params;
    std::map<std::string, CurveTable> curves;
    int line = 0;

    const Parameter& param(const std::string& p) const;
    double value(const std::string& p) const { return param(p).value; }
    const CurveTable& curve(const std::string& c) const;
    const std::string& ref(const std::string& r) const;
    std::string where() const;  ///< "force element 'name' (line N)"
};

/// An effect plugin the model file names (thorlx/effect_plugin.h): a shared
/// library adding force element types.
struct EffectPluginReference {
    std::string name;
    std::string library;  ///< as written: a path (relative to the model file) or a bare name
    std::string source;
    int line = 0;
};

/// A candidate effect the model file declares for a diagnosis, beside the
/// built-in catalogue (typically an effect of a plugin). Values in SI.
struct CandidateDescription {
    std::string name;
    std::string description;
    std::string strength;       ///< parameter path, zero in the base model
    double probe = 0, lower = 0, upper = 0;
    std::string dimension;      ///< SI unit of the strength (that of its parameter)
    std::string option;         ///< model option it needs ("" if none)
    std::string kind;           ///< stiffness, damping, friction, hysteresis, inertia, offset, gain
    std::string where;
    std::vector<std::string> lookalikes;
    int line = 0;
};

/// The whole model file.
/// Where a parameter sits: "element.param" names parameter `param` of force element
/// `element`; a name without a dot is a model-wide <thorlx:parameter> (a global).
/// The one place a path is split or joined.
struct ParameterPath {
    std::string element;  ///< "" for a global
    std::string name;

    static ParameterPath parse(const std::string& path);
    bool isGlobal() const { return element.empty(); }
    std::string str() const { return isGlobal() ? name : element + "." + name; }
};

struct ModelDescription {
    std::string file;         ///< path it was read from
    std::string robot_name;
    std::string side;         ///< "left" or "right"
    std::string root_link;
    std::vector<LinkDescription> links;
    std::vector<JointDescription> joints;
    std::vector<Site> sites;
    std::vector<LoadCellDescription> load_cells;
    std::vector<ForceElementDescription> forces;
    std::vector<ModelOption> options;
    std::vector<EffectPluginReference> effect_plugins;
    std::vector<CandidateDescription> candidates;
    std::map<std::string, Parameter> globals;  ///< model-wide parameters (e.g. ankle_joint_to_lower_cell)

    const LinkDescription* findLink(const std::string& name) const;
    const JointDescription* findJoint(const std::string& name) const;
    JointDescription* findJoint(const std::string& name);
    const Site& site(const std::string& name) const;
    const ForceElementDescription* findForce(const std::string& name) const;
    ForceElementDescription* findForce(const std::string& name);
    const Parameter& global(const std::string& name) const;
    const ModelOption* findOption(const std::string& name) const;

    /// Parameter by path "element.param" (or a global's name). Throws naming the path.
    Parameter& parameterByPath(const std::string& path);
    const Parameter& parameterByPath(const std::string& path) const;
    /// Every parameter path in the file, in file order of elements.
    std::vector<std::string> parameterPaths() const;
};

/// Reads and validates a model file (URDF via urdfdom plus the thorlx extension).
/// Throws thorlx::Error naming the file, line, element and problem.
ModelDescription readModelFile(const std::string& path);

}  // namespace thorlx
