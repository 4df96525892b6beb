// Writes modelDescription.xml (FMI 2.0, co-simulation) from the FMU's variable table.

#include "model_description_xml.h"

#include <map>
#include <set>
#include <sstream>

#include "fmu_variables.h"
#include "thorlx/error.h"

namespace thorlx::fmu {
namespace {

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

// The channel table's unit spellings as SI base-unit exponents (FMI 2.0 BaseUnit).
struct BaseUnit {
    int kg = 0, m = 0, s = 0, rad = 0;
};
const std::map<std::string, BaseUnit>& knownUnits() {
    static const std::map<std::string, BaseUnit> u = {
        {"s", {0, 0, 1, 0}},       {"m", {0, 1, 0, 0}},         {"m/s", {0, 1, -1, 0}},
        {"m/s**2", {0, 1, -2, 0}}, {"N", {1, 1, -2, 0}},        {"Nm", {1, 2, -2, 0}},
        {"J", {1, 2, -2, 0}},      {"rad", {0, 0, 0, 1}},       {"rad/s", {0, 0, -1, 1}},
    };
    return u;
}

const ChannelSpec* channelOf(const ChannelTable& table, const std::string& quantity) {
    for (const ChannelSpec& c : table.channels)
        if (c.quantity == quantity) return &c;
    return nullptr;
}

std::string causalityName(Causality c) {
    switch (c) {
    case Causality::Parameter: return "parameter";
    case Causality::Input: return "input";
    case Causality::Output: return "output";
    }
    return "local";
}

struct Row {
    const Variable* v;
    std::string unit, description;
};

// Every variable with its unit and description (Quantity outputs: from the channel table).
std::vector<Row> describedVariables(const ChannelTable& table) {
    std::vector<Row> rows;
    for (const Variable& v : variables()) {
        Row r{&v, v.unit, v.description};
        if (v.role == Role::Quantity) {
            const ChannelSpec* c = channelOf(table, v.name);
            if (!c)
                throw Error("thorlx-fmu-describe: the FMU output '" + v.name + "' is no quantity of the channel table " +
                            table.file + " (libthorlx/src/embed/fmu/fmu_variables.cpp lists it)");
            r.unit = c->unit;
            std::string code = c->iso_code;
            const auto s = code.find("{S}");
            if (s != std::string::npos) code.replace(s, 3, "LE");
            r.description = c->name + " [" + code + (s != std::string::npos ? ", RI for a right leg" : "") + "]; " +
                            c->polarity + "; " + c->frame;
        }
        if (!r.unit.empty() && !knownUnits().count(r.unit))
            throw Error("thorlx-fmu-describe: unit '" + r.unit + "' of '" + v.name +
                        "' has no SI base-unit definition (model_description_xml.cpp, knownUnits)");
        rows.push_back(r);
    }
    return rows;
}

}  // namespace

std::string writeVariablesMarkdown(const ChannelTable& table) {
    std::ostringstream md;
    md << "| name | causality | type | unit | start | description |\n|---|---|---|---|---|---|\n";
    for (const Row& r : describedVariables(table)) {
        const Variable& v = *r.v;
        std::string d = r.description;
        for (std::size_t i = 0; (i = d.find('|', i)) != std::string::npos; i += 2) d.replace(i, 1, "\\|");
        md << "| `" << v.name << "` | " << causalityName(v.causality) << " | "
           << (v.type == Type::Real ? "Real" : "String") << " | " << (r.unit.empty() ? "" : "`" + r.unit + "`") << " | "
           << (v.causality == Causality::Output ? "" : "`" + v.start + "`") << " | " << d << " |\n";
    }
    return md.str();
}

std::string writeModelDescription(const ChannelTable& table, const std::string& version) {
    const std::vector<Row> rows = describedVariables(table);
    std::set<std::string> units;
    for (const Row& r : rows)
        if (!r.unit.empty()) units.insert(r.unit);

    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- Written by thorlx-fmu-describe from libthorlx/src/embed/fmu/fmu_variables.cpp and the channel table: "
         "do not edit. -->\n"
      << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"thorlx_leg\" guid=\"" << guid() << "\"\n"
      << "  description=\"THOR-LX crash-dummy lower leg (Simbody). The host drives the knee clevis and loads the foot; "
         "the leg reports the knee reaction and its channels (SAE J211 axes: X forward, Y right, Z down; SI).\"\n"
      << "  author=\"libthorlx\" version=\"" << escape(version) << "\" generationTool=\"libthorlx thorlx-fmu-describe\"\n"
      << "  variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">\n"
      << "  <CoSimulation modelIdentifier=\"" << modelIdentifier() << "\" needsExecutionTool=\"false\"\n"
      << "    canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\"\n"
      << "    canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
      << "    canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\"\n"
      << "    providesDirectionalDerivative=\"false\"/>\n";
    x << "  <UnitDefinitions>\n";
    for (const std::string& u : units) {
        const BaseUnit& b = knownUnits().at(u);
        x << "    <Unit name=\"" << escape(u) << "\"><BaseUnit";
        if (b.kg) x << " kg=\"" << b.kg << "\"";
        if (b.m) x << " m=\"" << b.m << "\"";
        if (b.s) x << " s=\"" << b.s << "\"";
        if (b.rad) x << " rad=\"" << b.rad << "\"";
        x << "/></Unit>\n";
    }
    x << "  </UnitDefinitions>\n";
    x << "  <LogCategories>\n"
      << "    <Category name=\"logStatusError\" description=\"Errors (always logged)\"/>\n"
      << "    <Category name=\"logStatusWarning\" description=\"Warnings\"/>\n"
      << "    <Category name=\"logCalls\" description=\"Every FMI call\"/>\n"
      << "  </LogCategories>\n";
    x << "  <DefaultExperiment startTime=\"0\" stopTime=\"0.12\" stepSize=\"0.0001\"/>\n";
    x << "  <ModelVariables>\n";
    std::vector<int> outputs;
    int index = 0;
    for (const Row& r : rows) {
        const Variable& v = *r.v;
        ++index;
        if (v.causality == Causality::Output) outputs.push_back(index);
        x << "    <!-- " << index << " -->\n"
          << "    <ScalarVariable name=\"" << escape(v.name) << "\" valueReference=\"" << v.value_reference
          << "\" causality=\"" << causalityName(v.causality) << "\" variability=\""
          << (v.causality == Causality::Parameter ? "fixed" : "continuous") << "\"";
        if (v.causality == Causality::Parameter) x << " initial=\"exact\"";
        x << "\n      description=\"" << escape(r.description) << "\">\n";
        if (v.type == Type::String) {
            x << "      <String start=\"" << escape(v.start) << "\"/>\n";
        } else {
            x << "      <Real";
            if (!r.unit.empty()) x << " unit=\"" << escape(r.unit) << "\"";
            if (v.causality != Causality::Output) x << " start=\"" << escape(v.start) << "\"";
            x << "/>\n";
        }
        x << "    </ScalarVariable>\n";
    }
    x << "  </ModelVariables>\n";
    x << "  <ModelStructure>\n    <Outputs>\n";
    for (int i : outputs) x << "      <Unknown index=\"" << i << "\"/>\n";
    x << "    </Outputs>\n    <InitialUnknowns>\n";
    for (int i : outputs) x << "      <Unknown index=\"" << i << "\"/>\n";
    x << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    return x.str();
}

}  // namespace thorlx::fmu
