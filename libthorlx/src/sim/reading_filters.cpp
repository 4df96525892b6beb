#include "sim/reading_filters.h"

namespace thorlx::sim {

ReadingFilters::ReadingFilters(const Leg& leg, const std::vector<std::string>& channel_quantities, double sample_interval)
    : f_(channel_quantities.size()) {
    for (auto& [quantity, filter] : leg.makeReadingFilters(sample_interval))
        for (std::size_t k = 0; k < channel_quantities.size(); ++k)
            if (channel_quantities[k] == quantity) {
                f_[k].push_back(filter);
                ++count_;
            }
}

void ReadingFilters::apply(double t, double* row) {
    if (count_ == 0) return;
    for (std::size_t k = 0; k < f_.size(); ++k)
        for (auto& f : f_[k]) row[k] = f(t, row[k]);
}

}  // namespace thorlx::sim
