#pragma once
/// @file reading_filters.h
/// The model's filters of recorded readings (an instrument's lag and low-pass, a
/// plugin's saturation: ElementType::reading), channel by channel, for every run loop
/// that records channels: thorlx::simulate and LegInstance (and through it the C ABI
/// and the FMU), so a reading effect reads the same wherever the leg runs.
///
/// A filter is causal and keeps state: it is advanced once per recorded sample, in
/// time order, at the recording's interval. Without reading effects apply() changes
/// nothing, bit for bit.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "thorlx/leg.h"

namespace thorlx::sim {

class ReadingFilters {
public:
    ReadingFilters() = default;
    /// The leg's filters for channels of these quantities, sampled every @p sample_interval s.
    ReadingFilters(const Leg& leg, const std::vector<std::string>& channel_quantities, double sample_interval);
    bool empty() const { return count_ == 0; }
    /// Whether channel @p k has a filter.
    bool filters(std::size_t k) const { return k < f_.size() && !f_[k].empty(); }
    /// Filters the channels' readings at time @p t in place (row[k]: channel k).
    void apply(double t, double* row);

private:
    std::vector<std::vector<std::function<double(double, double)>>> f_;
    std::size_t count_ = 0;
};

}  // namespace thorlx::sim
