// The FMI 2.0 co-simulation functions of thorlx_leg.so over fmu::Component. Each one
// checks its component, runs its body in one try block and turns every exception into
// fmi2Error and a message through the host's logger: nothing C++ crosses the boundary,
// and misuse (a NULL component, a call out of order) is an error, never a crash.
// Functions the FMU does not support (FMU state, directional derivatives, input
// derivatives) return fmi2Error and say so.

#include <cstring>
#include <filesystem>
#include <string>

#include "fmi2/fmi2Functions.h"
#include "fmu_component.h"
#include "fmu_variables.h"
#include "thorlx/embed/leg_instance.h"
#include "thorlx/error.h"

using thorlx::fmu::Component;
using thorlx::fmu::FmuError;

namespace {

const char* const kError = "logStatusError";

// Runs body on the component; every failure becomes fmi2Error with the function's name.
template <class F>
fmi2Status guarded(fmi2Component c, const char* fn, F&& body) {
    if (!c) return fmi2Error;  // nothing to log to
    Component& comp = *static_cast<Component*>(c);
    try {
        comp.logCall(fn);
        return body(comp);
    } catch (const FmuError& e) {
        comp.log(fmi2Error, kError, std::string(fn) + ": " + e.what());
    } catch (const thorlx::embed::EmbedError& e) {
        comp.log(fmi2Error, kError, std::string(fn) + ": " + e.what());
    } catch (const thorlx::Error& e) {
        comp.log(fmi2Error, kError, std::string(fn) + ": " + e.what());
    } catch (const std::exception& e) {
        comp.log(fmi2Error, kError, std::string(fn) + ": internal error: " + e.what());
    } catch (...) {
        comp.log(fmi2Error, kError, std::string(fn) + ": internal error (an unknown exception)");
    }
    return fmi2Error;
}

fmi2Status unsupported(fmi2Component c, const char* fn, const char* why) {
    return guarded(c, fn, [&](Component&) -> fmi2Status { throw FmuError(std::string("not supported: ") + why); });
}

fmi2Status noVariables(fmi2Component c, const char* fn, const fmi2ValueReference vr[], size_t nvr, const char* type) {
    return guarded(c, fn, [&](Component&) {
        if (nvr == 0) return fmi2OK;
        throw FmuError(std::string("this FMU has no ") + type + " variables (value reference " +
                       (vr ? std::to_string(vr[0]) : std::string("array NULL")) + "): only Real and String");
        return fmi2Error;
    });
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return guarded(c, "fmi2SetDebugLogging", [&](Component& comp) {
        comp.setDebugLogging(loggingOn != fmi2False, nCategories, categories);
        return fmi2OK;
    });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    fmi2CallbackFunctions callbacks;
    std::memset(&callbacks, 0, sizeof callbacks);
    if (functions) callbacks = *functions;
    const std::string name = instanceName ? instanceName : "";
    auto refuse = [&](const std::string& why) -> fmi2Component {
        if (callbacks.logger) {
            std::string text;
            for (char ch : "fmi2Instantiate: " + why) text += ch == '%' ? std::string("%%") : std::string(1, ch);
            callbacks.logger(callbacks.componentEnvironment, name.c_str(), fmi2Error, kError, text.c_str());
        }
        return nullptr;
    };
    try {
        if (name.empty()) return refuse("instanceName is NULL or empty");
        if (fmuType != fmi2CoSimulation)
            return refuse("thorlx_leg is a co-simulation FMU: fmuType must be fmi2CoSimulation");
        const std::string guid = thorlx::fmu::guid();
        if (!fmuGUID || guid != fmuGUID)
            return refuse(std::string("fmuGUID ") + (fmuGUID ? fmuGUID : "NULL") + " is not this binary's " + guid +
                          ": the modelDescription.xml belongs to another build of thorlx_leg");
        if (!fmuResourceLocation || !*fmuResourceLocation)
            return refuse("fmuResourceLocation is NULL: the FMU needs its resources folder (model files, channel table)");
        std::string resources = thorlx::fmu::localPathOfUri(fmuResourceLocation);
        while (resources.size() > 1 && resources.back() == '/') resources.pop_back();
        if (!std::filesystem::is_regular_file(resources + "/thorlx_channels.csv"))
            return refuse("the resources folder " + resources + " (from fmuResourceLocation " + fmuResourceLocation +
                          ") lacks thorlx_channels.csv: is the FMU unpacked whole?");
        return new Component(name, resources, callbacks, loggingOn != fmi2False);
    } catch (const std::exception& e) {
        return refuse(e.what());
    } catch (...) {
        return refuse("internal error (an unknown exception)");
    }
}

void fmi2FreeInstance(fmi2Component c) {
    try {
        delete static_cast<Component*>(c);
    } catch (...) {
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return guarded(c, "fmi2SetupExperiment", [&](Component& comp) {
        comp.setupExperiment(toleranceDefined != fmi2False, tolerance, startTime, stopTimeDefined != fmi2False, stopTime);
        return fmi2OK;
    });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return guarded(c, "fmi2EnterInitializationMode", [&](Component& comp) {
        comp.enterInitializationMode();
        return fmi2OK;
    });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return guarded(c, "fmi2ExitInitializationMode", [&](Component& comp) {
        comp.exitInitializationMode();
        return fmi2OK;
    });
}

fmi2Status fmi2Terminate(fmi2Component c) {
    return guarded(c, "fmi2Terminate", [&](Component& comp) {
        comp.terminate();
        return fmi2OK;
    });
}

fmi2Status fmi2Reset(fmi2Component c) {
    return guarded(c, "fmi2Reset", [&](Component& comp) {
        comp.reset();
        return fmi2OK;
    });
}

// ---- values ---------------------------------------------------------------------------------

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return guarded(c, "fmi2GetReal", [&](Component& comp) {
        comp.getReal(vr, nvr, value);
        return fmi2OK;
    });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return guarded(c, "fmi2SetReal", [&](Component& comp) {
        comp.setReal(vr, nvr, value);
        return fmi2OK;
    });
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return guarded(c, "fmi2GetString", [&](Component& comp) {
        comp.getString(vr, nvr, value);
        return fmi2OK;
    });
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return guarded(c, "fmi2SetString", [&](Component& comp) {
        comp.setString(vr, nvr, value);
        return fmi2OK;
    });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    (void)value;
    return noVariables(c, "fmi2GetInteger", vr, nvr, "Integer");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    (void)value;
    return noVariables(c, "fmi2SetInteger", vr, nvr, "Integer");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    (void)value;
    return noVariables(c, "fmi2GetBoolean", vr, nvr, "Boolean");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    (void)value;
    return noVariables(c, "fmi2SetBoolean", vr, nvr, "Boolean");
}

// ---- co-simulation ------------------------------------------------------------------------

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    return guarded(c, "fmi2DoStep", [&](Component& comp) {
        comp.doStep(currentCommunicationPoint, communicationStepSize);
        return fmi2OK;
    });
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return unsupported(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending (canRunAsynchronuously is false)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
    (void)s;
    (void)value;
    return unsupported(c, "fmi2GetStatus", "fmi2DoStep never returns fmi2Pending, so there is no step status");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    return guarded(c, "fmi2GetRealStatus", [&](Component& comp) {
        if (s != fmi2LastSuccessfulTime) throw FmuError("only fmi2LastSuccessfulTime is a Real status");
        if (!value) throw FmuError("'value' is NULL");
        *value = comp.time();
        return fmi2OK;
    });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
    (void)s;
    (void)value;
    return unsupported(c, "fmi2GetIntegerStatus", "there is no Integer status in FMI 2.0");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    return guarded(c, "fmi2GetBooleanStatus", [&](Component&) {
        if (s != fmi2Terminated) throw FmuError("only fmi2Terminated is a Boolean status");
        if (!value) throw FmuError("'value' is NULL");
        *value = fmi2False;  // the leg never asks to stop the simulation
        return fmi2OK;
    });
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
    (void)s;
    (void)value;
    return unsupported(c, "fmi2GetStringStatus", "fmi2DoStep never returns fmi2Pending, so there is no pending status");
}

// ---- not supported (optional in FMI 2.0; modelDescription.xml says so) -----------------------

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    (void)FMUstate;
    return unsupported(c, "fmi2GetFMUstate", "canGetAndSetFMUstate is false");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    (void)FMUstate;
    return unsupported(c, "fmi2SetFMUstate", "canGetAndSetFMUstate is false");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    (void)FMUstate;
    return unsupported(c, "fmi2FreeFMUstate", "canGetAndSetFMUstate is false");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
    (void)FMUstate;
    (void)size;
    return unsupported(c, "fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    (void)FMUstate;
    (void)serializedState;
    (void)size;
    return unsupported(c, "fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
    (void)serializedState;
    (void)size;
    (void)FMUstate;
    return unsupported(c, "fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    return unsupported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives",
                       "canInterpolateInputs is false (the knee moves on at its velocity input over a step)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

}  // extern "C"
