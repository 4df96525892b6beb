// thorlx-fmu-describe: writes the FMU's modelDescription.xml (a build step of thorlx_leg.fmu),
// and the variables table of docs/embedding.md from the same table.
//
//   thorlx-fmu-describe CHANNEL_TABLE.csv OUT.xml VERSION
//   thorlx-fmu-describe --markdown CHANNEL_TABLE.csv           the table, on stdout
//   thorlx-fmu-describe --check-doc CHANNEL_TABLE.csv DOC.md   exit 1 if DOC.md's table differs

#include <fstream>
#include <iostream>
#include <sstream>

#include "model_description_xml.h"
#include "thorlx/error.h"

namespace {

const char* const kBegin = "<!-- fmu-variables begin -->\n";
const char* const kEnd = "<!-- fmu-variables end -->";

int checkDoc(const std::string& table, const std::string& path) {
    std::ifstream in(path);
    if (!in) throw thorlx::Error("thorlx-fmu-describe: cannot read " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    const std::size_t a = doc.find(kBegin), b = doc.find(kEnd);
    if (a == std::string::npos || b == std::string::npos || b < a)
        throw thorlx::Error("thorlx-fmu-describe: " + path + " lacks the markers " + kBegin + " ... " + kEnd);
    const std::string have = doc.substr(a + std::string(kBegin).size(), b - a - std::string(kBegin).size());
    if (have == table) {
        std::cout << path << ": the FMU's variables table is up to date\n";
        return 0;
    }
    std::cerr << path << ": the FMU's variables table differs from the FMU's own (fmu_variables.cpp, the channel "
              << "table). Replace it between the markers with the output of\n  thorlx-fmu-describe --markdown "
              << "data/channels/thorlx_channels.csv\nwhich is:\n"
              << table;
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "--markdown" && argc == 3) {
            std::cout << thorlx::fmu::writeVariablesMarkdown(thorlx::readChannelTable(argv[2]));
            return 0;
        }
        if (mode == "--check-doc" && argc == 4)
            return checkDoc(thorlx::fmu::writeVariablesMarkdown(thorlx::readChannelTable(argv[2])), argv[3]);
        if (argc != 4 || mode.compare(0, 2, "--") == 0) {
            std::cerr << "usage: thorlx-fmu-describe CHANNEL_TABLE.csv OUT.xml VERSION\n"
                         "       thorlx-fmu-describe --markdown CHANNEL_TABLE.csv\n"
                         "       thorlx-fmu-describe --check-doc CHANNEL_TABLE.csv DOC.md\n";
            return 2;
        }
        const std::string xml = thorlx::fmu::writeModelDescription(thorlx::readChannelTable(argv[1]), argv[3]);
        std::ofstream out(argv[2], std::ios::binary);
        out << xml;
        if (!out.flush()) throw thorlx::Error(std::string("thorlx-fmu-describe: cannot write ") + argv[2]);
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
    return 0;
}
