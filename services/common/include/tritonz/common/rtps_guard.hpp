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

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
    SequenceJump,          // a writer's sequence numbers jump further than RtpsSequenceTracker allows
    UnknownWriter,         // DATA, DATA_FRAG, HEARTBEAT or GAP from writer ENTITYID_UNKNOWN
    FragmentedDiscovery,   // an SPDP, SEDP or handshake sample in a DATA_FRAG that does not carry all of it
    ShortLease,            // an SPDP announcement whose lease is shorter than kMinParticipantLease
    FragmentMismatch,      // a DATA_FRAG whose sizes differ from its sample's first fragment
    BadSecurityMessage,    // a handshake message (stateless writer) whose counts or strings do not fit
    UnprotectedSecureMessage,  // DATA from the volatile message secure writer, not protected
    Unprotected,           // to a secure participant: a submessage neither protected nor of the handshake
};
inline constexpr std::size_t kRtpsDefectCount = static_cast<std::size_t>(RtpsDefect::Unprotected) + 1;

// A participant that announces a lease this short asks every peer to drop and rediscover it
// several times a second: Fast DDS 2.9 then removes its proxy while discovery still walks it
// (upstream PR #4220). Our profiles announce 3 s (lan) and 10 s (tether), Cyclone DDS 10 s.
inline constexpr std::chrono::milliseconds kMinParticipantLease{1000};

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

// Fast DDS 2.9's reliable readers step one sequence number at a time up to a heartbeat's firstSN
// (StatefulReader::NotifyChanges): one well-formed HEARTBEAT or GAP with a huge first number,
// forged as from a writer the reader has matched, stalls that receive thread for hours (the
// fuzzer found it). No stateless check can tell a forged jump from a real one, so this remembers
// the highest sequence number each remote writer has used and bounds how far one datagram may
// move it. A jump costs Fast DDS at most kMaxJump steps; a writer silent for kForgetAfter is
// forgotten, so a reader that was cut off (a lossy tether) rejoins under the first-sight bound.
class RtpsSequenceTracker {
public:
    // A datagram's writer-bearing submessages are all checked, however many it holds.
    static constexpr std::int64_t kMaxJump = 1 << 16;
    // First sight: 2^24 samples is 46 h of a 100 Hz writer. Past it, DATA from an unknown writer
    // still passes (DATA alone cannot stall a reader), HEARTBEAT and GAP do not.
    static constexpr std::int64_t kMaxFirstSequence = 1 << 24;
    static constexpr std::chrono::seconds kForgetAfter{30};
    static constexpr std::size_t kMaxWriters = 4096;

    // For a datagram check_rtps_datagram accepted; records what it admits.
    RtpsVerdict check(const std::uint8_t* data, std::size_t size, std::chrono::steady_clock::time_point now);
    std::size_t writers_known();

private:
    using WriterGuid = std::array<std::uint8_t, 16>;
    struct Seen {
        std::int64_t highest;
        std::chrono::steady_clock::time_point at;
    };
    std::mutex mutex_;
    std::map<WriterGuid, Seen> writers_;
};

// Fast DDS 2.9 reassembles a fragmented sample with the fragment and sample sizes of the first
// fragment it got (CacheChange_t::add_fragments) and copies the last fragment's bytes by that
// size, not by what the submessage holds: a later fragment of the same sample with another
// fragment size reads past the datagram. So the sizes of each sample's first fragment are kept,
// per writer and sequence number, and a fragment that disagrees is dropped. Bounded: the oldest
// entry makes room; a sample unfinished after kForgetAfter is forgotten.
class RtpsFragmentTracker {
public:
    static constexpr std::chrono::seconds kForgetAfter{30};
    static constexpr std::size_t kMaxSamples = 1024;

    // For a datagram check_rtps_datagram accepted; records the fragments it admits.
    RtpsVerdict check(const std::uint8_t* data, std::size_t size, std::chrono::steady_clock::time_point now);
    std::size_t samples_known();

private:
    using SampleKey = std::pair<std::array<std::uint8_t, 16>, std::int64_t>;  // writer GUID, sequence number
    struct Sizes {
        std::uint16_t fragment;
        std::uint32_t sample;
        std::chrono::steady_clock::time_point at;
    };
    std::mutex mutex_;
    std::map<SampleKey, Sizes> samples_;
};

// For a participant with DDS Security on (our governance: RTPS protection SIGN, discovery and
// liveliness protection, no unauthenticated participants): a conforming peer sends it nothing
// in the clear but SPDP announcements and handshake messages (DATA and DATA_FRAG from the SPDP
// and participant stateless message writers), INFO_* and PAD; everything else comes inside
// SRTPS_PREFIX/SRTPS_POSTFIX or SEC_PREFIX/SEC_POSTFIX, which only key holders can make. Fast
// DDS 2.9.1 takes clear submessages on protected endpoints too (fixed upstream in 2.10.3), so
// this closes every other parser path to peers without our keys. For a datagram
// check_rtps_datagram accepted.
RtpsVerdict check_protected_only(const std::uint8_t* data, std::size_t size);

using GuidPrefix = std::array<std::uint8_t, 12>;

// Whether a datagram check_rtps_datagram accepted carries an SPDP announcement (DATA or DATA_FRAG).
bool announces_participant(const std::uint8_t* data, std::size_t size);
// The one participant the handshake messages of a datagram check_rtps_datagram accepted are
// addressed to (their destination_participant_guid); nullopt when it carries none, a fragment of
// one, or messages to every participant or to several.
std::optional<GuidPrefix> handshake_addressee(const std::uint8_t* data, std::size_t size);

// What an SPDP announcement (an unfragmented DATA) in a datagram check_rtps_datagram accepted
// says of its participant: its GUID prefix and the UDPv4 unicast locators it listens on
// (metatraffic and default), as IPv4 address and port.
struct AnnouncedParticipant {
    std::array<std::uint8_t, 12> prefix{};
    std::vector<std::pair<std::array<std::uint8_t, 4>, std::uint32_t>> unicast;
};
std::optional<AnnouncedParticipant> announced_participant(const std::uint8_t* data, std::size_t size);

std::string_view defect_name(RtpsDefect defect);
std::string_view submessage_name(std::uint8_t id);

}  // namespace tritonz
