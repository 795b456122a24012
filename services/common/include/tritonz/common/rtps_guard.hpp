#pragma once
// Structural check of one RTPS datagram, done before Fast DDS parses it.
//
// Debian's Fast DDS 2.9.1 aborts on some malformed datagrams (an assertion in its statistics
// submessage reader) and lacks upstream's later parser fixes, and discovery datagrams are parsed
// before DDS Security authenticates anyone. This walks the RTPS header, every submessage and the
// parameter lists that discovery and inline QoS carry, and names the first thing that is not
// well formed, so the transport can drop the datagram whole. It only rejects what the RTPS 2.x
// wire format forbids (lengths that overrun, invalid sequence numbers and sets, impossible
// fragments, strings without their terminator) plus Fast DDS's own statistics submessage in any
// shape but the one Fast DDS writes; traffic of conforming implementations passes untouched.
// Pure byte parsing: no DDS, no allocation, safe for any input.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace tritonz {

enum class RtpsDefect : std::uint8_t {
    None,                  // well formed
    TooShort,              // shorter than the 20-byte RTPS header
    NotRtps,               // no "RTPS" magic
    UnsupportedVersion,    // protocol major version other than 2
    SubmessageTruncated,   // fewer than 4 bytes left for a submessage header
    SubmessageOverrun,     // a submessage length runs past the datagram
    SubmessageTooShort,    // shorter than the fixed part its kind needs
    BadSequenceNumber,     // writerSN <= 0, or a heartbeat range that cannot be
    BadSequenceSet,        // a sequence/fragment number set with base < 1, > 256 bits or a short bitmap
    BadFragment,           // DATA_FRAG numbers that describe no valid fragment of the sample
    SampleTooLarge,        // a fragmented sample larger than kMaxSampleBytes
    InlineQosOverrun,      // octetsToInlineQos points outside the submessage
    BadParameterList,      // a parameter overruns its list, or the list has no sentinel
    BadParameter,          // a known parameter shorter than its type, or a malformed string/sequence in it
    BadStatisticsSubmessage,  // Fast DDS's statistics submessage not exactly its size at the very end
    BadLocatorList,        // INFO_REPLY locator counts that overrun
};

// Fast DDS allocates a fragmented sample's whole size on its first fragment; bigger than any
// TritonZ sample (a JPEG frame is well under 1 MiB), so a forged size cannot exhaust memory.
inline constexpr std::uint32_t kMaxSampleBytes = 16u * 1024u * 1024u;

struct RtpsVerdict {
    RtpsDefect defect = RtpsDefect::None;
    std::uint32_t offset = 0;        // byte offset of the offending submessage or parameter
    std::uint8_t submessage_id = 0;  // of the offending submessage (0 for header defects)
    bool ok() const { return defect == RtpsDefect::None; }
    std::string describe() const;  // "DATA submessage at byte 20: parameter list without sentinel"
};

RtpsVerdict check_rtps_datagram(const std::uint8_t* data, std::size_t size);

std::string_view defect_name(RtpsDefect defect);
std::string_view submessage_name(std::uint8_t id);

}  // namespace tritonz
