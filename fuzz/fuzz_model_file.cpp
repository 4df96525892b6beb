// Fuzz target: the model-file reader (URDF through urdfdom, the thorlx extension
// through TinyXML). Any input either reads or throws thorlx::Error; a crash, a
// sanitizer report or another exception is a finding. A file that reads is
// built into a leg too (its force elements' checks), which must equally only
// succeed or throw thorlx::Error.
#include "fuzz_support.h"
#include "thorlx/error.h"
#include "thorlx/leg.h"
#include "thorlx/model_description.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = thorlx::fuzz::writeInput("model.urdf", data, size);
    try {
        const thorlx::ModelDescription m = thorlx::readModelFile(path);
        const thorlx::Leg leg(m, thorlx::LegConfiguration{});
    } catch (const thorlx::Error&) {
    }
    return 0;
}
