#pragma once
/// @file channel_table.h
/// The channel table: which leg quantity each output channel carries, with its
/// ISO-MME code, unit, default CFC class, instrument frame and J211 polarity.
/// It is data (data/channels/thorlx_channels.csv), not code: adding a channel
/// is a line in that file.

#include <string>
#include <vector>

namespace thorlx {

struct ChannelSpec {
    std::string iso_code;   ///< 16 characters; "{S}" in the file stands for the side (LE / RI)
    std::string name;
    std::string quantity;   ///< the leg quantity (see Leg::getQuantityNames)
    std::string unit;
    int cfc = 0;            ///< default SAE J211 class used when processing (0: none)
    std::string frame;
    std::string polarity;   ///< what a positive value means
    int line = 0;
};

struct ChannelTable {
    std::string file;
    std::vector<ChannelSpec> channels;
    /// Table rows for one side ("left" / "right"), with {S} replaced.
    std::vector<ChannelSpec> forSide(const std::string& side) const;
};

/// Reads the table; throws thorlx::Error naming the file, line and column on bad rows.
ChannelTable readChannelTable(const std::string& path);

/// The bundled table (data/channels/thorlx_channels.csv in the source or install tree).
std::string defaultChannelTablePath();
/// Root of the bundled data (models/, data/): the source tree for the library in its
/// build directory, else the installed tree beside the library (<libdir>/../share/thorlx,
/// wherever the install tree was moved); $THORLX_DATA_DIR overrides both.
std::string dataRoot();

}  // namespace thorlx
