// Names of the enumerations of comparison.h, as they appear in the JSON file,
// the terminal table and the report (lower case, one word: stable keys).
#include "thorlx/compare/comparison.h"

namespace thorlx::compare {

const char* toString(EventPhase p) {
    switch (p) {
        case EventPhase::PreImpact: return "pre-impact";
        case EventPhase::Loading: return "loading";
        case EventPhase::Peak: return "peak";
        case EventPhase::Unloading: return "unloading";
        case EventPhase::Rebound: return "rebound";
    }
    return "?";
}

const char* toString(Corridor c) {
    switch (c) {
        case Corridor::Inner: return "inner";
        case Corridor::Outer: return "outer";
    }
    return "?";
}

const char* toString(ErrorKind k) {
    switch (k) {
        case ErrorKind::None: return "none";
        case ErrorKind::Magnitude: return "magnitude";
        case ErrorKind::Phase: return "phase";
        case ErrorKind::Shape: return "shape";
    }
    return "?";
}

const char* toString(ValidationVerdict v) {
    switch (v) {
        case ValidationVerdict::kNotAssessed: return "not assessed";
        case ValidationVerdict::kWithinUncertainty: return "within uncertainty";
        case ValidationVerdict::kModelFormError: return "model-form error";
    }
    return "?";
}

}  // namespace thorlx::compare
