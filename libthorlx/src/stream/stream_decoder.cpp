#include "thorlx/stream/stream_decoder.h"

#include <cmath>

#include "lcm_wire.h"
#include "thorlx/error.h"

namespace thorlx::stream {

namespace {
constexpr std::int64_t kLargestPlausibleGap = 1000000;
}  // namespace

const char* toString(MessageKind kind) {
    switch (kind) {
        case MessageKind::Header: return "header";
        case MessageKind::Frame: return "frame";
        case MessageKind::End: return "end";
        case MessageKind::Progress: return "progress";
        case MessageKind::Foreign: return "foreign";
        case MessageKind::Malformed: return "malformed";
        case MessageKind::Ignored: return "ignored";
    }
    return "?";
}

StreamDecoder::StreamDecoder(DecoderOptions options) : options_(std::move(options)) {}

const ReceivedRun* StreamDecoder::findRun(const std::string& run_id) const {
    for (const ReceivedRun& r : runs_)
        if (r.run_id == run_id) return &r;
    return nullptr;
}

ReceivedRun& StreamDecoder::runFor(const std::string& run_id) {
    for (ReceivedRun& r : runs_)
        if (r.run_id == run_id) return r;
    runs_.emplace_back();
    runs_.back().run_id = run_id;
    expected_next_.push_back(-1);
    return runs_.back();
}

void StreamDecoder::warn(const std::string& w) const {
    if (on_warning) on_warning(w);
}

MessageKind StreamDecoder::bad(MessageKind kind, const std::string& channel, const std::string& why, ReceivedRun* run) {
    last_problem_ = std::string(toString(kind)) + " message on " + channel + ": " + why;
    if (kind == MessageKind::Foreign)
        ++counts_.foreign;
    else
        ++counts_.malformed;
    if (run) ++run->bad_messages;
    warn(last_problem_ + " (skipped)");
    return kind;
}

void StreamDecoder::gap(ReceivedRun& r, std::int64_t from, std::int64_t to) {
    const std::int64_t k = to - from + 1;
    if (k <= 0) return;
    r.lost += k;
    counts_.lost += k;
    r.gaps.push_back({from, to});
    warn("run " + r.run_id + ": " + std::to_string(k) + (k == 1 ? " frame" : " frames") + " lost (sequence " +
         std::to_string(from) + (k > 1 ? ".." + std::to_string(to) : "") + ")");
}

void StreamDecoder::takeFrame(ReceivedRun& r, std::int64_t seq, double t, const std::vector<double>& v) {
    const std::size_t n = v.size();
    if (r.frames == 0) {
        r.last.assign(n, 0.0);
        r.min.assign(n, INFINITY);
        r.max.assign(n, -INFINITY);
        r.t_min.assign(n, 0.0);
        r.t_max.assign(n, 0.0);
        r.first_sequence = seq;
    }
    for (std::size_t k = 0; k < n; ++k) {
        r.last[k] = v[k];
        if (v[k] < r.min[k]) { r.min[k] = v[k]; r.t_min[k] = t; }
        if (v[k] > r.max[k]) { r.max[k] = v[k]; r.t_max[k] = t; }
    }
    r.last_time = t;
    r.last_sequence = seq;
    ++r.frames;
    if (options_.keep_samples) {
        r.sequences.push_back(seq);
        r.times.push_back(t);
        r.values.insert(r.values.end(), v.begin(), v.end());
    }
}

MessageKind StreamDecoder::handle(const std::string& channel, const void* data, std::size_t size) {
    ++counts_.messages;
    const std::string prefix = options_.channel_prefix + "/";
    if (channel.compare(0, prefix.size(), prefix) != 0) {
        ++counts_.ignored;
        return MessageKind::Ignored;
    }
    const std::string rest = channel.substr(prefix.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || rest.find('/', slash + 1) != std::string::npos)
        return bad(MessageKind::Foreign, channel, "not <prefix>/<run_id>/<KIND>", nullptr);
    const std::string run_id = rest.substr(0, slash), kind = rest.substr(slash + 1);
    if (!options_.run_id.empty() && run_id != options_.run_id) {
        ++counts_.ignored;
        return MessageKind::Ignored;
    }
    const std::int64_t fp = wire::fingerprintOf(data, size);

    if (kind == "PROGRESS") {
        if (fp != thorlx_lcm::progress::getHash())
            return bad(MessageKind::Foreign, channel, "not a thorlx_lcm.progress (fingerprint differs)", nullptr);
        const std::string why = wire::checkProgress(data, size);
        thorlx_lcm::progress m;
        if (!why.empty() || m.decode(data, 0, int(size)) != int(size))
            return bad(MessageKind::Malformed, channel, why.empty() ? "does not decode" : why, nullptr);
        if (m.run_id != run_id) return bad(MessageKind::Malformed, channel, "carries run id '" + m.run_id + "'", nullptr);
        progress_.push_back(wire::fromLcm(m));
        ++counts_.progress;
        return MessageKind::Progress;
    }

    std::int64_t expected_fp;
    if (kind == "FRAME")
        expected_fp = thorlx_lcm::channel_frame::getHash();
    else if (kind == "HEADER")
        expected_fp = thorlx_lcm::run_header::getHash();
    else if (kind == "END")
        expected_fp = thorlx_lcm::run_end::getHash();
    else
        return bad(MessageKind::Foreign, channel, "unknown kind '" + kind + "' (HEADER, FRAME, END, PROGRESS)", nullptr);
    if (fp != expected_fp)
        return bad(MessageKind::Foreign, channel,
                   "not a thorlx_lcm." + std::string(kind == "FRAME" ? "channel_frame" : kind == "HEADER" ? "run_header"
                                                                                                         : "run_end") +
                       " (fingerprint differs)",
                   nullptr);

    if (kind == "FRAME") {
        const std::string why = wire::checkChannelFrame(data, size);
        thorlx_lcm::channel_frame m;
        ReceivedRun* known = nullptr;
        for (ReceivedRun& r : runs_)
            if (r.run_id == run_id) known = &r;
        if (!why.empty() || m.decode(data, 0, int(size)) != int(size))
            return bad(MessageKind::Malformed, channel, why.empty() ? "does not decode" : why, known);
        if (m.run_id != run_id) return bad(MessageKind::Malformed, channel, "carries run id '" + m.run_id + "'", known);
        if (m.sequence < 0 || !std::isfinite(m.time))
            return bad(MessageKind::Malformed, channel, "negative sequence or non-finite time", known);
        for (double v : m.values)
            if (!std::isfinite(v)) return bad(MessageKind::Malformed, channel, "a value is not finite", known);
        ReceivedRun& r = runFor(run_id);
        const std::size_t idx = std::size_t(&r - runs_.data());
        const std::size_t want = r.has_header ? r.header.channelCount() : r.frames > 0 ? r.last.size() : m.values.size();
        if (m.values.size() != want)
            return bad(MessageKind::Malformed, channel,
                       std::to_string(m.values.size()) + " values for " + std::to_string(want) + " channels", &r);
        std::int64_t& expected = expected_next_[idx];
        // A sequence number the run cannot reach is one malformed message, not
        // billions of lost frames: beyond the header's frame count, or (no header
        // yet) a jump of more than a million frames.
        if (r.has_header && r.header.sample_count > 0 && m.sequence >= r.header.frameCount())
            return bad(MessageKind::Malformed, channel,
                       "sequence " + std::to_string(m.sequence) + " beyond the run's " +
                           std::to_string(r.header.frameCount()) + " frames", &r);
        if (!r.has_header && expected >= 0 && m.sequence - expected > kLargestPlausibleGap)
            return bad(MessageKind::Malformed, channel,
                       "sequence " + std::to_string(m.sequence) + " jumps more than " +
                           std::to_string(kLargestPlausibleGap) + " frames past " + std::to_string(expected), &r);
        if (expected < 0) {
            if (m.sequence > 0) {
                r.joined_late = true;
                warn("run " + r.run_id + ": joined late, at frame " + std::to_string(m.sequence));
            }
        } else if (m.sequence < expected) {
            ++r.out_of_order;
            ++counts_.out_of_order;
            return MessageKind::Frame;
        } else if (m.sequence > expected) {
            gap(r, expected, m.sequence - 1);
        }
        expected = m.sequence + 1;
        takeFrame(r, m.sequence, m.time, m.values);
        ++counts_.frames;
        return MessageKind::Frame;
    }

    if (kind == "HEADER") {
        const std::string why = wire::checkRunHeader(data, size);
        thorlx_lcm::run_header m;
        if (!why.empty() || m.decode(data, 0, int(size)) != int(size))
            return bad(MessageKind::Malformed, channel, why.empty() ? "does not decode" : why, nullptr);
        if (m.run_id != run_id) return bad(MessageKind::Malformed, channel, "carries run id '" + m.run_id + "'", nullptr);
        RunHeader h = wire::fromLcm(m);
        const std::string invalid = h.validate();
        if (!invalid.empty() || m.next_sequence < 0)
            return bad(MessageKind::Malformed, channel, invalid.empty() ? "negative next_sequence" : invalid, nullptr);
        ReceivedRun& r = runFor(run_id);
        const std::size_t idx = std::size_t(&r - runs_.data());
        if (r.has_header) {
            if (h.iso_codes != r.header.iso_codes || h.decimation != r.header.decimation ||
                h.sample_rate_hz != r.header.sample_rate_hz)
                return bad(MessageKind::Malformed, channel, "a repeated header that changes the run's channels or rate", &r);
        } else {
            if (r.frames > 0 && r.last.size() != h.channelCount())
                return bad(MessageKind::Malformed, channel,
                           "header of " + std::to_string(h.channelCount()) + " channels after frames of " +
                               std::to_string(r.last.size()),
                           &r);
            r.header = std::move(h);
            r.has_header = true;
            if (expected_next_[idx] < 0 && r.frames == 0) {
                expected_next_[idx] = m.next_sequence;
                if (m.next_sequence > 0) {
                    r.joined_late = true;
                    warn("run " + r.run_id + ": joined late, at frame " + std::to_string(m.next_sequence));
                }
            }
        }
        ++counts_.headers;
        return MessageKind::Header;
    }

    // END
    const std::string why = wire::checkRunEnd(data, size);
    thorlx_lcm::run_end m;
    if (!why.empty() || m.decode(data, 0, int(size)) != int(size))
        return bad(MessageKind::Malformed, channel, why.empty() ? "does not decode" : why, nullptr);
    if (m.run_id != run_id) return bad(MessageKind::Malformed, channel, "carries run id '" + m.run_id + "'", nullptr);
    if (m.frames_total < 0 || m.frames_dropped < 0)
        return bad(MessageKind::Malformed, channel, "negative frame counts", nullptr);
    ReceivedRun& r = runFor(run_id);
    const std::size_t idx = std::size_t(&r - runs_.data());
    if ((r.has_header && r.header.sample_count > 0 && m.frames_total > r.header.frameCount()) ||
        (expected_next_[idx] >= 0 && m.frames_total - expected_next_[idx] > kLargestPlausibleGap))
        return bad(MessageKind::Malformed, channel, "frames_total " + std::to_string(m.frames_total) +
                                                        " is more than the run can have published", &r);
    if (!r.has_end) {
        r.has_end = true;
        r.end = {m.completed != 0, m.failure, m.samples, m.wall_s};
        r.end_frames_total = m.frames_total;
        r.end_frames_dropped = m.frames_dropped;
        std::int64_t& expected = expected_next_[idx];
        if (expected >= 0 && m.frames_total > expected) gap(r, expected, m.frames_total - 1);
        if (expected >= 0) expected = std::max(expected, m.frames_total);
    }
    ++counts_.ends;
    return MessageKind::End;
}

ChannelSet toChannelSet(const ReceivedRun& r) {
    const std::string what = "run " + r.run_id;
    if (!r.has_header) throw Error(what + ": no header received, so its channels are unknown");
    if (r.frames == 0 || r.times.empty()) throw Error(what + ": no frames received (or not kept)");
    if (!r.gaps.empty()) {
        std::string list;
        for (std::size_t i = 0; i < r.gaps.size() && i < 5; ++i)
            list += (i ? ", " : "") + std::to_string(r.gaps[i].first) +
                    (r.gaps[i].second > r.gaps[i].first ? ".." + std::to_string(r.gaps[i].second) : "");
        if (r.gaps.size() > 5) list += ", ...";
        throw Error(what + ": " + std::to_string(r.lost) + " frames lost (sequence " + list +
                    "): an ISO-MME data set needs every sample of its time base");
    }
    const RunHeader& h = r.header;
    const std::size_t n = h.channelCount();
    ChannelSet set;
    set.test_name = h.scenario.empty() ? r.run_id : h.scenario;
    set.t0 = r.times.front();
    set.dt = double(h.decimation) / h.sample_rate_hz;
    for (std::size_t k = 0; k < n; ++k) {
        Channel c{h.iso_codes[k], h.names[k], h.units[k], h.frames[k], h.cfc[k], {}};
        c.values.reserve(std::size_t(r.frames));
        for (std::int64_t i = 0; i < r.frames; ++i) c.values.push_back(r.values[std::size_t(i) * n + k]);
        set.channels.push_back(std::move(c));
    }
    return set;
}

}  // namespace thorlx::stream
