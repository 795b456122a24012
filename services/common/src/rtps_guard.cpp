#include "tritonz/common/rtps_guard.hpp"

#include <algorithm>
#include <string>

// Layouts are those of the RTPS 2.3 specification, section 9.4 (submessages) and 9.6.2
// (parameter ids). Every read below is preceded by a bounds check on the view it reads from.

namespace tritonz {

namespace {

enum : std::uint8_t {
    kPad = 0x01,
    kAckNack = 0x06,
    kHeartbeat = 0x07,
    kGap = 0x08,
    kInfoTs = 0x09,
    kInfoSrc = 0x0c,
    kInfoReplyIp4 = 0x0d,
    kInfoDst = 0x0e,
    kInfoReply = 0x0f,
    kNackFrag = 0x12,
    kHeartbeatFrag = 0x13,
    kData = 0x15,
    kDataFrag = 0x16,
    kSecBody = 0x30,
    kSecPrefix = 0x31,
    kSecPostfix = 0x32,
    kSrtpsPrefix = 0x33,
    kSrtpsPostfix = 0x34,
    kFastddsStatistics = 0x80,
};

constexpr std::size_t kRtpsHeaderSize = 20;
constexpr std::size_t kSubmessageHeaderSize = 4;
// sizeof(StatisticsSubmessageData) in Fast DDS 2.9: a locator (24), a timestamp (8) and a
// sequence of two uint64 and a uint16, padded (24). Its reader asserts the submessage has exactly
// this length and ends the datagram.
constexpr std::size_t kStatisticsBodySize = 56;
constexpr std::uint8_t kVendorEprosima[2] = {0x01, 0x0f};
constexpr std::uint8_t kEncapsulationPlCdrBe = 0x02;
constexpr std::uint8_t kEncapsulationPlCdrLe = 0x03;
constexpr std::uint32_t kMaxSetBits = 256;

// A bounded little- or big-endian view of part of the datagram.
struct View {
    const std::uint8_t* p;
    std::size_t n;
    bool le;

    bool has(std::size_t off, std::size_t len) const { return off <= n && len <= n - off; }
    std::uint16_t u16(std::size_t o) const {
        return le ? static_cast<std::uint16_t>(p[o] | (p[o + 1] << 8))
                  : static_cast<std::uint16_t>((p[o] << 8) | p[o + 1]);
    }
    std::uint32_t u32(std::size_t o) const {
        const std::uint32_t b0 = p[o], b1 = p[o + 1], b2 = p[o + 2], b3 = p[o + 3];
        return le ? (b0 | (b1 << 8) | (b2 << 16) | (b3 << 24)) : ((b0 << 24) | (b1 << 16) | (b2 << 8) | b3);
    }
    // SequenceNumber_t: int32 high, uint32 low.
    std::int64_t seq(std::size_t o) const {
        const auto high = static_cast<std::int32_t>(u32(o));
        return static_cast<std::int64_t>(static_cast<std::uint64_t>(static_cast<std::int64_t>(high)) << 32 |
                                         u32(o + 4));
    }
};

// Sequence numbers come from the wire: INT64_MAX + 1 must not overflow.
std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
    std::int64_t out = 0;
    return __builtin_add_overflow(a, b, &out) ? (b > 0 ? INT64_MAX : INT64_MIN) : out;
}

std::size_t align4(std::size_t v) { return (v + 3u) & ~static_cast<std::size_t>(3u); }

struct Failure {
    RtpsDefect defect;
    std::size_t offset;  // relative to the view that found it
};
constexpr Failure kOk{RtpsDefect::None, 0};

// A CDR string inside a parameter: uint32 length counting the terminating NUL, then the bytes.
// Advances `pos` past it, aligned to 4 for what follows.
bool read_string(const View& v, std::size_t& pos) {
    pos = align4(pos);
    if (!v.has(pos, 4)) return false;
    const std::uint32_t len = v.u32(pos);
    pos += 4;
    if (len == 0 || !v.has(pos, len) || v.p[pos + len - 1] != 0) return false;
    pos += len;
    return true;
}

// sequence<string>: a count, then that many strings (each at least 5 bytes: bounds the loop).
bool read_string_sequence(const View& v, std::size_t& pos) {
    pos = align4(pos);
    if (!v.has(pos, 4)) return false;
    const std::uint32_t count = v.u32(pos);
    pos += 4;
    if (count > (v.n - pos) / 5) return false;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (!read_string(v, pos)) return false;
    }
    return true;
}

bool read_octet_sequence(const View& v, std::size_t& pos) {
    pos = align4(pos);
    if (!v.has(pos, 4)) return false;
    const std::uint32_t len = v.u32(pos);
    pos += 4;
    if (!v.has(pos, len)) return false;
    pos += len;
    return true;
}

// Properties (name, value strings) then, if present, binary properties (name, octets): the body
// of PID_PROPERTY_LIST and the tail of a security DataHolder.
bool read_properties(const View& v, std::size_t& pos, bool binary_optional) {
    pos = align4(pos);
    if (!v.has(pos, 4)) return false;
    std::uint32_t count = v.u32(pos);
    pos += 4;
    // Each property takes at least 10 bytes (two lengths and two NULs): bounds the loop.
    if (count > (v.n - pos) / 10) return false;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (!read_string(v, pos) || !read_string(v, pos)) return false;
    }
    pos = align4(pos);
    if (binary_optional && !v.has(pos, 4)) return true;
    if (!v.has(pos, 4)) return false;
    count = v.u32(pos);
    pos += 4;
    if (count > (v.n - pos) / 9) return false;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (!read_string(v, pos) || !read_octet_sequence(v, pos)) return false;
    }
    return true;
}

// The value of one parameter, in its own bounded view. Only parameters whose shape Fast DDS
// parses are checked; others pass on their length alone.
bool parameter_value_ok(std::uint16_t pid, const View& v) {
    std::size_t pos = 0;
    switch (pid) {
        case 0x0005:  // PID_TOPIC_NAME
        case 0x0007:  // PID_TYPE_NAME
        case 0x0062:  // PID_ENTITY_NAME
            return read_string(v, pos);
        case 0x0029:  // PID_PARTITION
            return read_string_sequence(v, pos);
        case 0x002c:  // PID_USER_DATA
        case 0x002d:  // PID_GROUP_DATA
        case 0x002e:  // PID_TOPIC_DATA
            return read_octet_sequence(v, pos);
        case 0x0059:  // PID_PROPERTY_LIST
            return read_properties(v, pos, true);
        case 0x1001:  // PID_IDENTITY_TOKEN
        case 0x1002:  // PID_PERMISSIONS_TOKEN
        case 0x1006:  // PID_IDENTITY_STATUS_TOKEN
            return read_string(v, pos) && read_properties(v, pos, false);
        case 0x1004:  // PID_ENDPOINT_SECURITY_INFO: two uint32 masks
        case 0x1005:  // PID_PARTICIPANT_SECURITY_INFO
            return v.n >= 8;
        case 0x0035:  // PID_CONTENT_FILTER_PROPERTY: four strings, then the expression's parameters
            for (int i = 0; i < 4; ++i) {
                if (!read_string(v, pos)) return false;
            }
            return read_string_sequence(v, pos);
        case 0x8006:  // Fast DDS's PID_DATASHARING: uint32 count, then uint64 domain ids; read from any vendor
            return v.has(0, 4) && v.u32(0) <= (v.n - 4) / 8;
        case 0x0073: {  // PID_DATA_REPRESENTATION: sequence<int16>
            if (!v.has(0, 4)) return false;
            return v.u32(0) <= (v.n - 4) / 2;
        }
        case 0x002f:  // PID_UNICAST_LOCATOR
        case 0x0030:  // PID_MULTICAST_LOCATOR
        case 0x0031:  // PID_DEFAULT_UNICAST_LOCATOR
        case 0x0032:  // PID_METATRAFFIC_UNICAST_LOCATOR
        case 0x0033:  // PID_METATRAFFIC_MULTICAST_LOCATOR
        case 0x0048:  // PID_DEFAULT_MULTICAST_LOCATOR
            return v.n >= 24;
        case 0x0050:  // PID_PARTICIPANT_GUID
        case 0x0053:  // PID_GROUP_GUID
        case 0x005a:  // PID_ENDPOINT_GUID
        case 0x0070:  // PID_KEY_HASH
            return v.n >= 16;
        case 0x0002:  // PID_PARTICIPANT_LEASE_DURATION
        case 0x0004:  // PID_TIME_BASED_FILTER
        case 0x0023:  // PID_DEADLINE
        case 0x0027:  // PID_LATENCY_BUDGET
        case 0x002b:  // PID_LIFESPAN
            return v.n >= 8;
        case 0x001a:  // PID_RELIABILITY: kind + max blocking time
        case 0x001b:  // PID_LIVELINESS: kind + lease duration
            return v.n >= 12;
        case 0x000f:  // PID_DOMAIN_ID
        case 0x0058:  // PID_BUILTIN_ENDPOINT_SET
        case 0x0071:  // PID_STATUS_INFO
        case 0x0034:  // PID_PARTICIPANT_MANUAL_LIVELINESS_COUNT
            return v.n >= 4;
        case 0x0015:  // PID_PROTOCOL_VERSION
        case 0x0016:  // PID_VENDORID
            return v.n >= 2;
        default:
            return true;
    }
}

// A parameter list from `pos` within `v`, ending with PID_SENTINEL; the values of the parameters
// Fast DDS decodes (discovery data and inline QoS) are checked too.
Failure check_parameter_list(const View& v, std::size_t pos, std::size_t* end_out) {
    const std::size_t start = pos;
    constexpr std::uint16_t kPidSentinel = 0x0001;
    constexpr std::uint16_t kPidPad = 0x0000;
    while (true) {
        if (!v.has(pos, 4)) return {RtpsDefect::BadParameterList, pos};
        const std::uint16_t pid = v.u16(pos);
        const std::uint16_t len = v.u16(pos + 2);
        if (pid == kPidSentinel) {
            if (end_out != nullptr) *end_out = pos + 4;
            return kOk;
        }
        if (!v.has(pos + 4, len)) return {RtpsDefect::BadParameterList, pos};
        // Vendor-specific ids (0x8000 set) mean different things per vendor: length only.
        if (pid != kPidPad && !parameter_value_ok(pid, View{v.p + pos + 4, len, v.le})) {
            return {RtpsDefect::BadParameter, pos};
        }
        // Fast DDS starts each parameter at a 4-byte boundary of the list, whatever the length
        // says: walk where it walks.
        pos = start + align4(pos - start + 4 + len);
    }
}

// SequenceNumberSet (base SN, numBits, bitmap words) at `pos`; `base_min` is the lowest valid base.
Failure check_sn_set(const View& v, std::size_t pos, std::int64_t base_min, std::size_t* end_out) {
    if (!v.has(pos, 12)) return {RtpsDefect::SubmessageTooShort, pos};
    if (v.seq(pos) < base_min) return {RtpsDefect::BadSequenceSet, pos};
    const std::uint32_t bits = v.u32(pos + 8);
    if (bits > kMaxSetBits) return {RtpsDefect::BadSequenceSet, pos};
    const std::size_t words = (bits + 31u) / 32u;
    if (!v.has(pos + 12, 4 * words)) return {RtpsDefect::BadSequenceSet, pos};
    *end_out = pos + 12 + 4 * words;
    return kOk;
}

Failure check_fragment_set(const View& v, std::size_t pos, std::size_t* end_out) {
    if (!v.has(pos, 8)) return {RtpsDefect::SubmessageTooShort, pos};
    if (v.u32(pos) < 1) return {RtpsDefect::BadSequenceSet, pos};
    const std::uint32_t bits = v.u32(pos + 4);
    if (bits > kMaxSetBits) return {RtpsDefect::BadSequenceSet, pos};
    const std::size_t words = (bits + 31u) / 32u;
    if (!v.has(pos + 8, 4 * words)) return {RtpsDefect::BadSequenceSet, pos};
    *end_out = pos + 8 + 4 * words;
    return kOk;
}

// What a builtin writer's samples are, for the ones whose payload Fast DDS decodes before any
// peer is authenticated (RTPS 9.3.1.3, DDS Security 7.4.5). Entity ids are byte arrays.
enum class Carried {
    Other,
    Discovery,         // SPDP and SEDP, plain and secure: parameter lists
    StatelessMessage,  // the authentication handshake: ParticipantGenericMessage in plain CDR
    SecureVolatile,    // crypto tokens: only ever sent protected
};

Carried carried_by(const std::uint8_t* id) {
    const std::uint32_t v = (std::uint32_t{id[0]} << 24) | (std::uint32_t{id[1]} << 16) | (std::uint32_t{id[2]} << 8) | id[3];
    switch (v) {
        case 0x000100c2:  // SPDP participant
        case 0x000003c2:  // SEDP publications
        case 0x000004c2:  // SEDP subscriptions
        case 0xff0101c2:  // secure SPDP participant
        case 0xff0003c2:  // secure SEDP publications
        case 0xff0004c2:  // secure SEDP subscriptions
            return Carried::Discovery;
        case 0x000201c3:  // participant stateless message writer
            return Carried::StatelessMessage;
        case 0xff0202c3:  // participant volatile message secure writer
            return Carried::SecureVolatile;
        default:
            return Carried::Other;
    }
}

bool is_participant_writer(const std::uint8_t* id) {
    return (id[0] == 0x00 && id[1] == 0x01 && id[2] == 0x00 && id[3] == 0xc2) ||
           (id[0] == 0xff && id[1] == 0x01 && id[2] == 0x01 && id[3] == 0xc2);
}

// The lease Fast DDS 2.9.1 takes from an SPDP list (PID_PARTICIPANT_LEASE_DURATION: int32
// seconds, uint32 fraction), in milliseconds; the list was checked. It keeps the last of several
// (the shortest is taken here) and, when there is none, 0: a proxy that expires at once, removed
// by the event thread while the receive thread still walks it.
std::int64_t announced_lease_ms(const View& pl) {
    std::int64_t shortest = INT64_MAX;
    bool found = false;
    std::size_t pos = 0;
    while (pl.has(pos, 4) && pl.u16(pos) != 0x0001) {
        const std::uint16_t len = pl.u16(pos + 2);
        if (pl.u16(pos) == 0x0002 && len >= 8) {
            const auto seconds = static_cast<std::int32_t>(pl.u32(pos + 4));
            shortest = std::min(shortest, std::int64_t{seconds} * 1000 + (std::int64_t{pl.u32(pos + 8)} * 1000 >> 32));
            found = true;
        }
        pos = align4(pos + 4 + len);
    }
    return found ? shortest : 0;
}

// A serialized discovery sample of `n` bytes at `pos`: a parameter list when its encapsulation
// says so. (Fast DDS also labels its liveliness messages PL_CDR_LE though they are plain CDR:
// only discovery writers' payloads are walked as lists.)
Failure check_discovery_sample(const View& sub, std::size_t pos, std::size_t n, bool key_only) {
    if (n < 4 || !sub.has(pos, n)) return {RtpsDefect::SubmessageTooShort, pos};
    // Fast DDS reads only the second byte of the encapsulation id (ParameterList.hpp): so must we.
    const std::uint8_t encapsulation = sub.p[pos + 1];
    if (encapsulation != kEncapsulationPlCdrBe && encapsulation != kEncapsulationPlCdrLe) return kOk;
    const View pl{sub.p + pos + 4, n - 4, encapsulation == kEncapsulationPlCdrLe};
    Failure f = check_parameter_list(pl, 0, nullptr);
    f.offset += pos + 4;
    if (f.defect == RtpsDefect::None && !key_only && is_participant_writer(sub.p + 8) &&
        announced_lease_ms(pl) < kMinParticipantLease.count()) {
        return {RtpsDefect::ShortLease, pos + 4};
    }
    return f;
}

// A handshake message (CDRMessage::readParticipantGenericMessage in 2.9.1): two message
// identities and three GUIDs (96 bytes), a class id, then a sequence of DataHolders (a class id,
// properties, binary properties). Fast DDS reads its counts and lengths unchecked (upstream's
// 2025 fixes): every one must fit.
Failure check_stateless_message(const View& sub, std::size_t pos, std::size_t n) {
    if (n < 4 || !sub.has(pos, n)) return {RtpsDefect::SubmessageTooShort, pos};
    const std::uint8_t encapsulation = sub.p[pos + 1];
    if (encapsulation != 0x00 && encapsulation != 0x01) return kOk;  // Fast DDS ignores it: CDR_BE or CDR_LE only
    const View m{sub.p + pos + 4, n - 4, encapsulation == 0x01};
    constexpr std::size_t kFixedPart = 96;
    std::size_t at = kFixedPart;
    const Failure bad{RtpsDefect::BadSecurityMessage, pos + 4};
    if (!m.has(0, kFixedPart) || !read_string(m, at)) return bad;
    at = align4(at);
    if (!m.has(at, 4)) return bad;
    const std::uint32_t holders = m.u32(at);
    at += 4;
    // A DataHolder takes at least 16 bytes (a class id of one NUL and two counts): bounds the loop.
    if (holders > (m.n - at) / 16) return bad;
    for (std::uint32_t i = 0; i < holders; ++i) {
        if (!read_string(m, at) || !read_properties(m, at, false)) return bad;
    }
    return kOk;
}

// `n` bytes of serialized sample (or only its key) at `pos`, from the writer named in the submessage.
Failure check_builtin_sample(const View& sub, std::size_t pos, std::size_t n, bool key_only) {
    switch (carried_by(sub.p + 8)) {
        case Carried::Discovery: return check_discovery_sample(sub, pos, n, key_only);
        case Carried::StatelessMessage: return check_stateless_message(sub, pos, n);
        default: return kOk;
    }
}

Failure check_data_payload(const View& sub, std::size_t pos, bool key_only) {
    if (!sub.has(pos, 4)) return {RtpsDefect::SubmessageTooShort, pos};
    return check_builtin_sample(sub, pos, sub.n - pos, key_only);
}

Failure check_data(const View& sub, std::uint8_t flags) {
    const bool inline_qos = (flags & 0x02) != 0;
    const bool payload = (flags & 0x0c) != 0;  // D (data) or K (key)
    constexpr std::uint16_t kOctetsToInlineQos = 16;  // readerId, writerId, writerSN
    if (!sub.has(0, 4 + kOctetsToInlineQos)) return {RtpsDefect::SubmessageTooShort, 0};
    const std::uint16_t to_qos = sub.u16(2);
    if (to_qos < kOctetsToInlineQos || !sub.has(4, to_qos)) return {RtpsDefect::InlineQosOverrun, 2};
    if (sub.seq(12) < 1) return {RtpsDefect::BadSequenceNumber, 12};
    std::size_t pos = 4u + to_qos;
    if (inline_qos) {
        if (Failure f = check_parameter_list(sub, pos, &pos); f.defect != RtpsDefect::None) return f;
    }
    if (payload) return check_data_payload(sub, pos, (flags & 0x04) == 0);  // K without D: a serialized key
    return kOk;
}

Failure check_data_frag(const View& sub, std::uint8_t flags) {
    const bool inline_qos = (flags & 0x02) != 0;
    constexpr std::uint16_t kOctetsToInlineQos = 28;  // ids, writerSN, fragment numbers, sizes
    if (!sub.has(0, 4 + kOctetsToInlineQos)) return {RtpsDefect::SubmessageTooShort, 0};
    const std::uint16_t to_qos = sub.u16(2);
    if (to_qos < kOctetsToInlineQos || !sub.has(4, to_qos)) return {RtpsDefect::InlineQosOverrun, 2};
    if (sub.seq(12) < 1) return {RtpsDefect::BadSequenceNumber, 12};
    const std::uint64_t first_fragment = sub.u32(20);
    const std::uint64_t fragments = sub.u16(24);
    const std::uint64_t fragment_size = sub.u16(26);
    const std::uint64_t sample_size = sub.u32(28);
    if (sample_size > kMaxSampleBytes) return {RtpsDefect::SampleTooLarge, 28};
    if (first_fragment < 1 || fragments < 1 || fragment_size < 1 || sample_size < 1) {
        return {RtpsDefect::BadFragment, 20};
    }
    const std::uint64_t start = (first_fragment - 1) * fragment_size;
    if (start >= sample_size || fragment_size > sample_size) return {RtpsDefect::BadFragment, 20};
    // Fast DDS 2.9.1 reserves exactly the sample's size and writes a 4-byte "next missing
    // fragment" index at each fragment's 4-aligned start: past the buffer when the last fragment
    // starts fewer than 4 bytes (after alignment) before the sample's end, or fragments are under
    // 4 bytes (CVE-2025-62799; upstream reserves more since). Such a sample cannot be taken safely.
    const std::uint64_t last_start = (sample_size + fragment_size - 1) / fragment_size * fragment_size - fragment_size;
    if (fragment_size < 4 || align4(last_start) + 4 > sample_size) return {RtpsDefect::BadFragment, 26};
    std::size_t pos = 4u + to_qos;
    if (inline_qos) {
        if (Failure f = check_parameter_list(sub, pos, &pos); f.defect != RtpsDefect::None) return f;
    }
    // The payload may carry up to 3 bytes of padding that align the submessage. An empty one
    // makes Fast DDS 2.9 free the inline QoS it points into the datagram (a bad free, upstream's
    // fix came after Debian's version; found by the fuzzer). One shorter than the fragments it
    // claims is read past its end: Fast DDS copies the last fragment by the sample's size.
    const std::uint64_t bytes = sub.n - pos;
    const std::uint64_t claimed = std::min(fragments * fragment_size, sample_size - start);
    if (bytes == 0 || bytes < claimed || bytes > fragments * fragment_size + 3 || bytes > sample_size - start + 3) {
        return {RtpsDefect::BadFragment, pos};
    }
    // Discovery and handshake samples are checked whole or not let in: one that comes in a
    // single DATA_FRAG is checked as a DATA is; one split over several is dropped (docs/security.md).
    const Carried carried = carried_by(sub.p + 8);
    if (carried == Carried::Discovery || carried == Carried::StatelessMessage) {
        if (first_fragment != 1 || claimed < sample_size) return {RtpsDefect::FragmentedDiscovery, 20};
        return check_builtin_sample(sub, pos, sample_size, (flags & 0x04) != 0);  // DATA_FRAG's K flag
    }
    return kOk;
}

Failure check_locator_list(const View& sub, std::size_t pos, std::size_t* end_out) {
    if (!sub.has(pos, 4)) return {RtpsDefect::BadLocatorList, pos};
    const std::uint32_t count = sub.u32(pos);
    if (count > (sub.n - pos - 4) / 24) return {RtpsDefect::BadLocatorList, pos};
    *end_out = pos + 4 + 24u * count;
    return kOk;
}

// No writer is ENTITYID_UNKNOWN. Fast DDS 2.9's best-effort readers take such a DATA as from a
// trusted writer, and with exclusive ownership then assert that it is matched (StatelessReader::
// change_received): one datagram aborted propulsion through its pilot/command reader.
bool unknown_writer(const View& sub, std::size_t at) {
    return sub.has(at, 4) && sub.p[at] == 0 && sub.p[at + 1] == 0 && sub.p[at + 2] == 0 && sub.p[at + 3] == 0;
}

Failure check_submessage(std::uint8_t id, std::uint8_t flags, const View& sub, bool eprosima, bool at_end) {
    std::size_t end = 0;
    const bool data_kind = id == kData || id == kDataFrag;
    const bool writer_kind = id == kHeartbeat || id == kGap || id == kHeartbeatFrag;
    if ((data_kind && unknown_writer(sub, 8)) || (writer_kind && unknown_writer(sub, 4))) {
        return {RtpsDefect::UnknownWriter, data_kind ? 8u : 4u};
    }
    // Fast DDS 2.9.1 hands a clear submessage to a protected reader (fixed upstream in 2.10.3):
    // crypto tokens from anyone at all. A conforming peer sends them only protected (SEC_* kinds).
    if (data_kind && sub.has(8, 4) && carried_by(sub.p + 8) == Carried::SecureVolatile) {
        return {RtpsDefect::UnprotectedSecureMessage, 8};
    }
    switch (id) {
        case kData:
            return check_data(sub, flags);
        case kDataFrag:
            return check_data_frag(sub, flags);
        case kHeartbeat: {
            if (!sub.has(0, 28)) return {RtpsDefect::SubmessageTooShort, 0};
            const std::int64_t first = sub.seq(8);
            const std::int64_t last = sub.seq(16);
            if (first < 1 || last < 0 || saturating_add(last, 1) < first) return {RtpsDefect::BadSequenceNumber, 8};
            return kOk;
        }
        case kHeartbeatFrag:
            if (!sub.has(0, 24)) return {RtpsDefect::SubmessageTooShort, 0};
            if (sub.seq(8) < 1) return {RtpsDefect::BadSequenceNumber, 8};
            if (sub.u32(16) < 1) return {RtpsDefect::BadFragment, 16};
            return kOk;
        case kAckNack: {
            // Readers acknowledge "nothing yet" with base 0 in some implementations: allowed.
            if (Failure f = check_sn_set(sub, 8, 0, &end); f.defect != RtpsDefect::None) return f;
            if (!sub.has(end, 4)) return {RtpsDefect::SubmessageTooShort, end};
            return kOk;
        }
        case kGap: {
            if (!sub.has(0, 16)) return {RtpsDefect::SubmessageTooShort, 0};
            if (sub.seq(8) < 1) return {RtpsDefect::BadSequenceNumber, 8};
            return check_sn_set(sub, 16, 1, &end);
        }
        case kNackFrag: {
            if (!sub.has(0, 16)) return {RtpsDefect::SubmessageTooShort, 0};
            if (sub.seq(8) < 1) return {RtpsDefect::BadSequenceNumber, 8};
            if (Failure f = check_fragment_set(sub, 16, &end); f.defect != RtpsDefect::None) return f;
            if (!sub.has(end, 4)) return {RtpsDefect::SubmessageTooShort, end};
            return kOk;
        }
        case kInfoTs:
            if ((flags & 0x02) == 0 && !sub.has(0, 8)) return {RtpsDefect::SubmessageTooShort, 0};
            return kOk;
        case kInfoSrc:
            return sub.has(0, 20) ? kOk : Failure{RtpsDefect::SubmessageTooShort, 0};
        case kInfoDst:
            return sub.has(0, 12) ? kOk : Failure{RtpsDefect::SubmessageTooShort, 0};
        case kInfoReplyIp4:
            return sub.has(0, (flags & 0x02) != 0 ? 16 : 8) ? kOk : Failure{RtpsDefect::SubmessageTooShort, 0};
        case kInfoReply: {
            if (Failure f = check_locator_list(sub, 0, &end); f.defect != RtpsDefect::None) return f;
            if ((flags & 0x02) != 0) return check_locator_list(sub, end, &end);
            return kOk;
        }
        case kFastddsStatistics:
            // Vendor-specific ids mean something else to other vendors.
            if (eprosima && (sub.n != kStatisticsBodySize || !at_end)) {
                return {RtpsDefect::BadStatisticsSubmessage, 0};
            }
            return kOk;
        case kPad:
        case kSecBody:
        case kSecPrefix:
        case kSecPostfix:
        case kSrtpsPrefix:
        case kSrtpsPostfix:
        default:
            // Unknown ids are skipped by every receiver (RTPS 9.4.5.1.1); their length fits.
            return kOk;
    }
}

// One submessage as a receiver walks them: `body` is bounded by its length (or, for length 0,
// the rest of the datagram, RTPS 9.4.5.1.3), `last` when nothing follows it.
struct Submessage {
    std::uint8_t id;
    std::uint8_t flags;
    View body;
    std::size_t offset;  // of its header in the datagram
    bool last;
};

// Calls `visit` for each submessage after the header, stopping at the first verdict that is not
// ok; a truncated header or a length past the datagram is a defect of its own.
template <class Visit>
RtpsVerdict for_each_submessage(const std::uint8_t* data, std::size_t size, Visit visit) {
    std::size_t pos = kRtpsHeaderSize;
    // A datagram with only a header is valid and carries nothing.
    while (pos < size) {
        if (size - pos < kSubmessageHeaderSize) {
            return {RtpsDefect::SubmessageTruncated, static_cast<std::uint32_t>(pos), 0};
        }
        const std::uint8_t id = data[pos];
        const std::uint8_t flags = data[pos + 1];
        const bool le = (flags & 0x01) != 0;
        std::size_t length = View{data + pos, kSubmessageHeaderSize, le}.u16(2);
        const std::size_t body = pos + kSubmessageHeaderSize;
        // Length 0 means "up to the end of the datagram", except for the two kinds that are
        // legitimately empty.
        const bool open_ended = length == 0 && id != kPad && id != kInfoTs;
        if (open_ended) length = size - body;
        if (length > size - body) return {RtpsDefect::SubmessageOverrun, static_cast<std::uint32_t>(pos), id};
        const std::size_t next = body + align4(length);
        const RtpsVerdict v = visit(Submessage{id, flags, View{data + body, length, le}, pos, open_ended || next >= size});
        if (!v.ok()) return v;
        if (open_ended) break;
        pos = next;
    }
    return {};
}

}  // namespace

RtpsVerdict check_rtps_datagram(const std::uint8_t* data, std::size_t size) {
    if (data == nullptr || size < kRtpsHeaderSize) return {RtpsDefect::TooShort, 0, 0};
    if (data[0] != 'R' || data[1] != 'T' || data[2] != 'P' || data[3] != 'S') return {RtpsDefect::NotRtps, 0, 0};
    if (data[4] != 2) return {RtpsDefect::UnsupportedVersion, 4, 0};
    const bool eprosima = data[6] == kVendorEprosima[0] && data[7] == kVendorEprosima[1];
    return for_each_submessage(data, size, [&](const Submessage& m) -> RtpsVerdict {
        const Failure f = check_submessage(m.id, m.flags, m.body, eprosima, m.last);
        if (f.defect != RtpsDefect::None) {
            return {f.defect, static_cast<std::uint32_t>(m.offset + kSubmessageHeaderSize + f.offset), m.id};
        }
        return {};
    });
}

std::string_view defect_name(RtpsDefect defect) {
    switch (defect) {
        case RtpsDefect::None: return "well formed";
        case RtpsDefect::TooShort: return "shorter than an RTPS header";
        case RtpsDefect::NotRtps: return "not RTPS";
        case RtpsDefect::UnsupportedVersion: return "unsupported RTPS major version";
        case RtpsDefect::SubmessageTruncated: return "truncated submessage header";
        case RtpsDefect::SubmessageOverrun: return "submessage length overruns the datagram";
        case RtpsDefect::SubmessageTooShort: return "submessage shorter than its fixed part";
        case RtpsDefect::BadSequenceNumber: return "invalid sequence number";
        case RtpsDefect::BadSequenceSet: return "invalid sequence or fragment number set";
        case RtpsDefect::BadFragment: return "impossible fragment numbers or sizes";
        case RtpsDefect::SampleTooLarge: return "fragmented sample larger than 16 MiB";
        case RtpsDefect::InlineQosOverrun: return "octetsToInlineQos outside the submessage";
        case RtpsDefect::BadParameterList: return "parameter list overrun or without sentinel";
        case RtpsDefect::BadParameter: return "malformed parameter value";
        case RtpsDefect::BadStatisticsSubmessage: return "statistics submessage of the wrong size or place";
        case RtpsDefect::BadLocatorList: return "locator list overruns the submessage";
        case RtpsDefect::SequenceJump: return "sequence numbers jump further than a writer can";
        case RtpsDefect::UnknownWriter: return "from writer ENTITYID_UNKNOWN";
        case RtpsDefect::FragmentedDiscovery: return "discovery or handshake sample split over several fragments";
        case RtpsDefect::ShortLease: return "participant lease shorter than 1 s";
        case RtpsDefect::FragmentMismatch: return "fragment sizes differ from the sample's first fragment";
        case RtpsDefect::BadSecurityMessage: return "malformed authentication handshake message";
        case RtpsDefect::UnprotectedSecureMessage: return "crypto tokens sent unprotected";
        case RtpsDefect::Unprotected: return "unprotected, to a secure participant";
    }
    return "unknown defect";
}

std::string_view submessage_name(std::uint8_t id) {
    switch (id) {
        case kPad: return "PAD";
        case kAckNack: return "ACKNACK";
        case kHeartbeat: return "HEARTBEAT";
        case kGap: return "GAP";
        case kInfoTs: return "INFO_TS";
        case kInfoSrc: return "INFO_SRC";
        case kInfoReplyIp4: return "INFO_REPLY_IP4";
        case kInfoDst: return "INFO_DST";
        case kInfoReply: return "INFO_REPLY";
        case kNackFrag: return "NACK_FRAG";
        case kHeartbeatFrag: return "HEARTBEAT_FRAG";
        case kData: return "DATA";
        case kDataFrag: return "DATA_FRAG";
        case kSecBody: return "SEC_BODY";
        case kSecPrefix: return "SEC_PREFIX";
        case kSecPostfix: return "SEC_POSTFIX";
        case kSrtpsPrefix: return "SRTPS_PREFIX";
        case kSrtpsPostfix: return "SRTPS_POSTFIX";
        case kFastddsStatistics: return "FASTDDS_STATISTICS";
        default: return "unknown";
    }
}

namespace {

using Guid = std::array<std::uint8_t, 16>;

// Calls `visit(writer, m)` for each DATA, DATA_FRAG, HEARTBEAT, HEARTBEAT_FRAG and GAP of a
// datagram check_rtps_datagram accepted, with the writer's GUID: the datagram's prefix, or the
// last INFO_SRC's. Stops at the first verdict that is not ok.
template <class Visit>
RtpsVerdict for_each_writer_submessage(const std::uint8_t* data, std::size_t size, Visit visit) {
    Guid writer{};
    std::copy(data + 8, data + 20, writer.begin());
    return for_each_submessage(data, size, [&](const Submessage& m) -> RtpsVerdict {
        std::size_t writer_at = 0;
        switch (m.id) {
            case kInfoSrc:
                std::copy(m.body.p + 8, m.body.p + 20, writer.begin());
                return {};
            case kData:
            case kDataFrag:
                writer_at = 8;
                break;
            case kHeartbeat:
            case kHeartbeatFrag:
            case kGap:
                writer_at = 4;
                break;
            default:
                return {};
        }
        std::copy(m.body.p + writer_at, m.body.p + writer_at + 4, writer.begin() + 12);
        return visit(static_cast<const Guid&>(writer), m);
    });
}

// The highest sequence number a writer-bearing submessage claims its writer has reached.
std::int64_t claimed_reach(const Submessage& m) {
    const View& sub = m.body;
    switch (m.id) {
        case kData:
        case kDataFrag:
            return sub.seq(12);
        case kHeartbeat:
            return saturating_add(sub.seq(16), 1);  // firstSN may be lastSN + 1
        case kHeartbeatFrag:
            return sub.seq(8);
        default:  // kGap
            return std::max(sub.seq(8), saturating_add(sub.seq(16), sub.u32(24)));
    }
}

}  // namespace

RtpsVerdict RtpsSequenceTracker::check(const std::uint8_t* data, std::size_t size,
                                       std::chrono::steady_clock::time_point now) {
    std::lock_guard lock(mutex_);
    auto limit_of = [&](const WriterGuid& writer, bool& known) {
        auto it = writers_.find(writer);
        known = it != writers_.end() && now - it->second.at < kForgetAfter;
        return known ? saturating_add(it->second.highest, kMaxJump) : kMaxFirstSequence;
    };
    // Every submessage is checked against what was known before the datagram; only then is
    // anything recorded, so a datagram that is dropped moves no bound.
    const RtpsVerdict verdict = for_each_writer_submessage(data, size, [&](const Guid& writer, const Submessage& m) -> RtpsVerdict {
        bool known = false;
        const bool data_only = m.id == kData || m.id == kDataFrag;  // cannot stall a reader on its own
        if (claimed_reach(m) > limit_of(writer, known) && !(data_only && !known)) {
            return {RtpsDefect::SequenceJump, static_cast<std::uint32_t>(m.offset), m.id};
        }
        return {};
    });
    if (!verdict.ok()) return verdict;
    for_each_writer_submessage(data, size, [&](const Guid& writer, const Submessage& m) -> RtpsVerdict {
        bool known = false;
        const std::int64_t highest = claimed_reach(m);
        if (highest > limit_of(writer, known)) return {};  // DATA past the first-sight bound: not a vouch
        auto it = writers_.find(writer);
        if (it == writers_.end()) {
            if (writers_.size() >= kMaxWriters) {
                std::erase_if(writers_, [&](const auto& w) { return now - w.second.at >= kForgetAfter; });
            }
            if (writers_.size() >= kMaxWriters) return {};  // full of live writers: first-sight bound only
            writers_.emplace(writer, Seen{highest, now});
        } else {
            const bool expired = now - it->second.at >= kForgetAfter;
            it->second.highest = expired ? highest : std::max(it->second.highest, highest);
            it->second.at = now;
        }
        return {};
    });
    return {};
}

RtpsVerdict RtpsFragmentTracker::check(const std::uint8_t* data, std::size_t size,
                                       std::chrono::steady_clock::time_point now) {
    std::lock_guard lock(mutex_);
    return for_each_writer_submessage(data, size, [&](const Guid& writer, const Submessage& m) -> RtpsVerdict {
        if (m.id != kDataFrag) return {};
        const Sizes sizes{m.body.u16(26), m.body.u32(28), now};
        const SampleKey key{writer, m.body.seq(12)};
        auto it = samples_.find(key);
        if (it != samples_.end() && now - it->second.at < kForgetAfter) {
            if (it->second.fragment != sizes.fragment || it->second.sample != sizes.sample) {
                return {RtpsDefect::FragmentMismatch, static_cast<std::uint32_t>(m.offset), m.id};
            }
            it->second.at = now;
            return {};
        }
        if (it != samples_.end()) {
            it->second = sizes;
            return {};
        }
        if (samples_.size() >= kMaxSamples) {
            std::erase_if(samples_, [&](const auto& e) { return now - e.second.at >= kForgetAfter; });
        }
        if (samples_.size() >= kMaxSamples) {
            samples_.erase(std::min_element(samples_.begin(), samples_.end(), [](const auto& a, const auto& b) {
                return a.second.at < b.second.at;
            }));
        }
        samples_.emplace(key, sizes);
        return {};
    });
}

RtpsVerdict check_protected_only(const std::uint8_t* data, std::size_t size) {
    bool in_message = false;     // between SRTPS_PREFIX and SRTPS_POSTFIX
    bool in_submessage = false;  // between SEC_PREFIX and SEC_POSTFIX
    return for_each_submessage(data, size, [&](const Submessage& m) -> RtpsVerdict {
        switch (m.id) {
            // Fast DDS verifies a protected message only when SRTPS_PREFIX comes first
            // (SecurityManager::decode_rtps_message); one further in is skipped as unknown and
            // what follows it parsed in the clear. (A forged SEC_PREFIX fails its check and
            // ends the datagram's parsing, so those may stand anywhere.)
            case kSrtpsPrefix:
                if (m.offset != kRtpsHeaderSize) break;
                in_message = true;
                return {};
            case kSrtpsPostfix: in_message = false; return {};
            case kSecPrefix: in_submessage = true; return {};
            case kSecPostfix: in_submessage = false; return {};
            case kSecBody:
            case kPad:
            case kInfoTs:
            case kInfoSrc:
            case kInfoDst:
            case kInfoReply:
            case kInfoReplyIp4:
            case kFastddsStatistics:  // appended after SRTPS_POSTFIX; its shape is checked above
                return {};
            default:
                break;
        }
        if (in_message || in_submessage) return {};
        if ((m.id == kData || m.id == kDataFrag) && m.body.has(8, 4)) {
            const std::uint8_t* writer = m.body.p + 8;
            if (is_participant_writer(writer) || carried_by(writer) == Carried::StatelessMessage) return {};
        }
        return {RtpsDefect::Unprotected, static_cast<std::uint32_t>(m.offset), m.id};
    });
}

bool announces_participant(const std::uint8_t* data, std::size_t size) {
    bool found = false;
    for_each_writer_submessage(data, size, [&](const Guid&, const Submessage& m) -> RtpsVerdict {
        found = found || ((m.id == kData || m.id == kDataFrag) && is_participant_writer(m.body.p + 8));
        return {};
    });
    return found;
}

std::optional<AnnouncedParticipant> announced_participant(const std::uint8_t* data, std::size_t size) {
    constexpr std::uint16_t kPidSentinel = 0x0001, kPidDefaultUnicast = 0x0031, kPidMetatrafficUnicast = 0x0032;
    constexpr std::uint32_t kLocatorKindUdpV4 = 1;
    std::optional<AnnouncedParticipant> out;
    for_each_writer_submessage(data, size, [&](const Guid& writer, const Submessage& m) -> RtpsVerdict {
        if (out || m.id != kData || (m.flags & 0x04) == 0 || !is_participant_writer(m.body.p + 8)) {
            return {};
        }
        // check_data passed it: the inline QoS and the payload's list fit the submessage.
        const View& sub = m.body;
        std::size_t pos = 4u + sub.u16(2);
        if ((m.flags & 0x02) != 0 && check_parameter_list(sub, pos, &pos).defect != RtpsDefect::None) {
            return {};
        }
        if (!sub.has(pos, 4) || (sub.p[pos + 1] != kEncapsulationPlCdrBe && sub.p[pos + 1] != kEncapsulationPlCdrLe)) {
            return {};
        }
        const View pl{sub.p + pos + 4, sub.n - pos - 4, sub.p[pos + 1] == kEncapsulationPlCdrLe};
        AnnouncedParticipant a;
        std::copy(writer.begin(), writer.begin() + 12, a.prefix.begin());
        for (std::size_t at = 0; pl.has(at, 4) && pl.u16(at) != kPidSentinel;) {
            const std::uint16_t pid = pl.u16(at), len = pl.u16(at + 2);
            // Locator_t: kind (int32), port (uint32), address (16 octets; IPv4 in the last 4).
            if ((pid == kPidDefaultUnicast || pid == kPidMetatrafficUnicast) && len >= 24 && pl.has(at + 4, 24) &&
                pl.u32(at + 4) == kLocatorKindUdpV4) {
                std::array<std::uint8_t, 4> ip{};
                std::copy(pl.p + at + 4 + 8 + 12, pl.p + at + 4 + 8 + 16, ip.begin());
                a.unicast.emplace_back(ip, pl.u32(at + 8));
            }
            at = align4(at + 4 + len);
        }
        out = std::move(a);
        return {};
    });
    return out;
}

std::optional<GuidPrefix> handshake_addressee(const std::uint8_t* data, std::size_t size) {
    std::optional<GuidPrefix> to;
    bool unclear = false;
    for_each_writer_submessage(data, size, [&](const Guid&, const Submessage& m) -> RtpsVerdict {
        if ((m.id != kData && m.id != kDataFrag) || carried_by(m.body.p + 8) != Carried::StatelessMessage) {
            return {};
        }
        const View& sub = m.body;
        std::size_t pos = 4u + sub.u16(2);
        if (m.id != kData || (m.flags & 0x04) == 0 ||
            ((m.flags & 0x02) != 0 && check_parameter_list(sub, pos, &pos).defect != RtpsDefect::None)) {
            unclear = true;  // a fragment or no payload: the addressee is not in this datagram
            return {};
        }
        // After the encapsulation: message_identity and related_message_identity (a GUID and an
        // int64 each), then destination_participant_guid.
        constexpr std::size_t kDestination = 4 + 24 + 24;
        if (!sub.has(pos, kDestination + 16)) {
            unclear = true;
            return {};
        }
        GuidPrefix addressee;
        std::copy(sub.p + pos + kDestination, sub.p + pos + kDestination + 12, addressee.begin());
        if (std::all_of(addressee.begin(), addressee.end(), [](std::uint8_t b) { return b == 0; }) ||
            (to && *to != addressee)) {
            unclear = true;  // to every participant, or to two
            return {};
        }
        to = addressee;
        return {};
    });
    return unclear ? std::nullopt : to;
}

std::size_t RtpsFragmentTracker::samples_known() {
    std::lock_guard lock(mutex_);
    return samples_.size();
}

std::size_t RtpsSequenceTracker::writers_known() {
    std::lock_guard lock(mutex_);
    return writers_.size();
}

std::string RtpsVerdict::describe() const {
    if (ok()) return "well formed";
    std::string out;
    if (defect == RtpsDefect::TooShort || defect == RtpsDefect::NotRtps || defect == RtpsDefect::UnsupportedVersion) {
        out = "header";
    } else {
        out = std::string(submessage_name(submessage_id)) + " submessage";
    }
    out += " at byte " + std::to_string(offset) + ": " + std::string(defect_name(defect));
    return out;
}

}  // namespace tritonz
