// Fuzz target: the channel-file readers: the CSV channel file, the plain
// two-column CSV of thorlx-compare --pair, and an ISO-MME data set (the input
// split at the first NUL byte into the .mme file and one channel file 001).
// Each reads or throws thorlx::Error.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "fuzz_support.h"
#include "thorlx/compare/plain_csv.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace fs = std::filesystem;
    const std::string csv = thorlx::fuzz::writeInput("channels.csv", data, size);
    try {
        (void)thorlx::io::readChannelCsv(csv);
    } catch (const thorlx::Error&) {
    }
    try {
        (void)thorlx::compare::readPlainCsv(csv);
    } catch (const thorlx::Error&) {
    }
    const std::uint8_t* nul = std::find(data, data + size, std::uint8_t(0));
    const fs::path dir = thorlx::fuzz::scratch() / "set";
    fs::create_directories(dir / "Channel");
    {
        std::ofstream(dir / "set.mme", std::ios::binary).write(reinterpret_cast<const char*>(data), nul - data);
        const std::uint8_t* rest = nul == data + size ? nul : nul + 1;
        std::ofstream(dir / "Channel" / "set.001", std::ios::binary)
            .write(reinterpret_cast<const char*>(rest), data + size - rest);
    }
    try {
        (void)thorlx::io::readIsoMme(dir.string());
    } catch (const thorlx::Error&) {
    }
    return 0;
}
