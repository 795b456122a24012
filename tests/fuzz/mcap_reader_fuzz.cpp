// libFuzzer target over the MCAP reader: what `tritonz bag` and `tritonz play` do with a file from
// anywhere (a cut dive, a damaged SD card, a file that is not ours). Properties beyond "no crash,
// no sanitizer report, no hang": every failure is an McapError (a sentence, not an abort), and a
// file read by a scan hands out exactly the messages its scan counted.
// Seeds: whole, uncompressed and cut files from unit_recording (McapSeeds).
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "tritonz/recording/mcap.hpp"

using namespace tritonz::recording;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Reader reader = Reader::from_bytes(std::vector<std::uint8_t>(data, data + size));
    try {
        const Summary s = reader.summary();
        std::uint64_t visited = 0;
        reader.for_each_message([&](const Channel&, const Message&) { return ++visited, true; });
        if (!s.has_summary && visited != s.statistics.message_count) {
            std::abort();  // the scan counted other messages than it hands out
        }
    } catch (const McapError&) {
    }
    return 0;
}
