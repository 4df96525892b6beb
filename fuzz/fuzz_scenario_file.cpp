// Fuzz target: the scenario reader (strict JSON, every field checked). A
// scenario names its model file; inputs that point at the bundled one are read
// whole. Reads or throws thorlx::Error, nothing else.
#include "fuzz_support.h"
#include "thorlx/error.h"
#include "thorlx/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = thorlx::fuzz::writeInput("scenario.json", data, size);
    try {
        (void)thorlx::readScenarioFile(path);
    } catch (const thorlx::Error&) {
    }
    return 0;
}
