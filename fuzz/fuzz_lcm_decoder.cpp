// Fuzz target: an LCM log file through the log reader and the stream decoder
// (what thorlx-monitor --log-to-iso and a live monitor run on whatever
// arrives). The reader reads or throws thorlx::Error; the decoder never throws:
// it counts what it cannot use.
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "thorlx/error.h"
#include "thorlx/stream/lcm_log.h"
#include "thorlx/stream/stream_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = thorlx::fuzz::writeInput("stream.lcmlog", data, size);
    thorlx::stream::StreamDecoder decoder{thorlx::stream::DecoderOptions{}};
    try {
        thorlx::stream::readLcmLog(path, [&](const thorlx::stream::RawMessage& m) { decoder.handle(m.channel, m.data, m.size); });
    } catch (const thorlx::Error&) {
    }
    for (const auto& r : decoder.runs())
        if (r.frames > 0) {
            try {
                (void)thorlx::stream::toChannelSet(r);
            } catch (const thorlx::Error&) {
            }
        }
    return 0;
}
