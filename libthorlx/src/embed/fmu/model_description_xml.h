#pragma once
/// @file model_description_xml.h
/// modelDescription.xml of the FMU, written from its variable table (fmu_variables.h);
/// the Quantity outputs take unit and description from the channel table.

#include <string>

#include "thorlx/channel_table.h"

namespace thorlx::fmu {

/// The whole document. version: the FMU's version attribute (the library version).
/// Throws thorlx::Error for a Quantity output the channel table lacks or a unit it cannot
/// express in SI base units.
std::string writeModelDescription(const ChannelTable& table, const std::string& version);

/// The variables as a Markdown table (docs/embedding.md carries it between the markers
/// <!-- fmu-variables begin --> and <!-- fmu-variables end -->; ctest fmu.docs checks it).
std::string writeVariablesMarkdown(const ChannelTable& table);

}  // namespace thorlx::fmu
