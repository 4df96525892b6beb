// thorlx-fmu-describe: writes the FMU's modelDescription.xml (a build step of thorlx_leg.fmu).
//
//   thorlx-fmu-describe CHANNEL_TABLE.csv OUT.xml VERSION

#include <fstream>
#include <iostream>

#include "model_description_xml.h"
#include "thorlx/error.h"

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: thorlx-fmu-describe CHANNEL_TABLE.csv OUT.xml VERSION\n";
        return 2;
    }
    try {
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
