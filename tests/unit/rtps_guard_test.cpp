// The RTPS guard: what conforming traffic looks like passes, each malformation the guard exists
// for is named, and every datagram recorded from the running stack (tests/fuzz/corpus) passes.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tritonz/common/rtps_guard.hpp"

namespace tritonz {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put16(Bytes& b, std::uint16_t v) {  // little endian: every builder below sets the E flag
    b.push_back(static_cast<std::uint8_t>(v));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put32(Bytes& b, std::uint32_t v) {
    put16(b, static_cast<std::uint16_t>(v));
    put16(b, static_cast<std::uint16_t>(v >> 16));
}
void put_sn(Bytes& b, std::int64_t sn) {
    put32(b, static_cast<std::uint32_t>(static_cast<std::uint64_t>(sn) >> 32));
    put32(b, static_cast<std::uint32_t>(sn));
}
void put_entity(Bytes& b, std::uint32_t id) {  // entity ids are octet arrays, most significant first
    for (int shift = 24; shift >= 0; shift -= 8) b.push_back(static_cast<std::uint8_t>(id >> shift));
}
void pad4(Bytes& b) {
    while (b.size() % 4 != 0) b.push_back(0);
}

Bytes header(std::uint8_t vendor_hi = 0x01, std::uint8_t vendor_lo = 0x0f) {
    Bytes b{'R', 'T', 'P', 'S', 2, 3, vendor_hi, vendor_lo};
    for (int i = 0; i < 12; ++i) b.push_back(static_cast<std::uint8_t>(0xa0 + i));
    return b;
}

void submessage(Bytes& b, std::uint8_t id, std::uint8_t flags, const Bytes& body) {
    b.push_back(id);
    b.push_back(static_cast<std::uint8_t>(flags | 0x01));
    put16(b, static_cast<std::uint16_t>(body.size()));
    b.insert(b.end(), body.begin(), body.end());
}

void param(Bytes& pl, std::uint16_t pid, const Bytes& value) {
    put16(pl, pid);
    put16(pl, static_cast<std::uint16_t>(value.size()));
    pl.insert(pl.end(), value.begin(), value.end());
    pad4(pl);  // the next parameter starts 4-aligned whatever this one's length
}
Bytes cdr_string(const std::string& s) {
    Bytes b;
    put32(b, static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
    pad4(b);
    return b;
}
Bytes sentinel() {
    Bytes b;
    put16(b, 0x0001);
    put16(b, 0);
    return b;
}

// A DATA with a PL_CDR_LE payload, as SPDP and SEDP send.
Bytes data_body(std::int64_t sn, const Bytes& parameter_list, std::uint16_t to_qos = 16) {
    Bytes b;
    put16(b, 0);
    put16(b, to_qos);
    put_entity(b, 0x000100c7);  // reader: SPDP
    put_entity(b, 0x000100c2);  // writer: SPDP
    put_sn(b, sn);
    for (int i = 16; i < to_qos; ++i) b.push_back(0);
    b.push_back(0x00);
    b.push_back(0x03);  // PL_CDR_LE
    put16(b, 0);
    b.insert(b.end(), parameter_list.begin(), parameter_list.end());
    return b;
}

Bytes spdp_like_list() {
    Bytes pl;
    Bytes guid(16, 0xab);
    param(pl, 0x0050, guid);
    Bytes lease;
    put32(lease, 3);  // the lan profile's 3 s
    put32(lease, 0);
    param(pl, 0x0002, lease);
    param(pl, 0x0062, cdr_string("tritonz-propulsion"));
    Bytes props;
    put32(props, 1);
    auto name = cdr_string("fastdds.physical_data.host");
    auto value = cdr_string("rov");
    props.insert(props.end(), name.begin(), name.end());
    props.insert(props.end(), value.begin(), value.end());
    put32(props, 0);  // no binary properties
    param(pl, 0x0059, props);
    Bytes partitions;
    put32(partitions, 1);
    auto part = cdr_string("tritonz/rov");
    partitions.insert(partitions.end(), part.begin(), part.end());
    param(pl, 0x0029, partitions);
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    return pl;
}

Bytes statistics_body() { return Bytes(56, 0); }

RtpsVerdict check(const Bytes& b) { return check_rtps_datagram(b.data(), b.size()); }

TEST(RtpsGuard, AcceptsAHeaderOnlyAndAWellFormedDiscoveryDatagramWithItsStatisticsSubmessage) {
    EXPECT_TRUE(check(header()).ok());
    Bytes d = header();
    Bytes ts;
    put32(ts, 100);
    put32(ts, 0);
    submessage(d, 0x09, 0, ts);
    submessage(d, 0x15, 0x04, data_body(1, spdp_like_list()));
    submessage(d, 0x80, 0, statistics_body());
    const auto v = check(d);
    EXPECT_TRUE(v.ok()) << v.describe();
}

TEST(RtpsGuard, RejectsBadHeaders) {
    EXPECT_EQ(check(Bytes{'R', 'T', 'P', 'S'}).defect, RtpsDefect::TooShort);
    Bytes d = header();
    d[0] = 'X';
    EXPECT_EQ(check(d).defect, RtpsDefect::NotRtps);
    d = header();
    d[4] = 3;
    EXPECT_EQ(check(d).defect, RtpsDefect::UnsupportedVersion);
    EXPECT_EQ(check_rtps_datagram(nullptr, 0).defect, RtpsDefect::TooShort);
}

TEST(RtpsGuard, RejectsSubmessagesThatOverrunOrAreTruncated) {
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, spdp_like_list()));
    d.resize(d.size() - 8);  // the length now claims 8 bytes that are not there
    auto v = check(d);
    EXPECT_EQ(v.defect, RtpsDefect::SubmessageOverrun);
    EXPECT_EQ(v.offset, 20u);
    EXPECT_EQ(v.submessage_id, 0x15);

    d = header();
    d.push_back(0x01);
    d.push_back(0x01);  // two bytes of a submessage header
    EXPECT_EQ(check(d).defect, RtpsDefect::SubmessageTruncated);
}

TEST(RtpsGuard, FastDdsStatisticsSubmessageMustBeItsSizeAndLast) {
    // The shape that aborts Debian's Fast DDS 2.9.1: right length, not at the end.
    Bytes d = header();
    submessage(d, 0x80, 0, statistics_body());
    submessage(d, 0x01, 0, Bytes(4, 0));
    auto v = check(d);
    EXPECT_EQ(v.defect, RtpsDefect::BadStatisticsSubmessage);
    EXPECT_EQ(v.describe(), "FASTDDS_STATISTICS submessage at byte 24: statistics submessage of the wrong size or place");

    d = header();
    submessage(d, 0x80, 0, Bytes(40, 0));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadStatisticsSubmessage);

    // Length 0 means "to the end": valid when exactly the statistics' size remains.
    d = header();
    d.insert(d.end(), {0x80, 0x01, 0x00, 0x00});
    d.resize(d.size() + 56, 0);
    EXPECT_TRUE(check(d).ok());

    // 0x80 is vendor-specific: from another vendor it is not Fast DDS's and passes.
    d = header(0x01, 0x10);  // Cyclone DDS
    submessage(d, 0x80, 0, Bytes(40, 0));
    submessage(d, 0x01, 0, Bytes(4, 0));
    EXPECT_TRUE(check(d).ok());
}

TEST(RtpsGuard, RejectsDataWithBadOffsetsSequenceNumbersOrPayloadLists) {
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, spdp_like_list()));
    d[26] = 0x00;
    d[27] = 0x04;  // octetsToInlineQos 1024, past the submessage's end
    EXPECT_EQ(check(d).defect, RtpsDefect::InlineQosOverrun);
    d[26] = 8;
    d[27] = 0;  // inside the fixed part
    EXPECT_EQ(check(d).defect, RtpsDefect::InlineQosOverrun);

    d = header();
    submessage(d, 0x15, 0x04, data_body(0, spdp_like_list()));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadSequenceNumber);
    d = header();
    submessage(d, 0x15, 0x04, data_body(-1, spdp_like_list()));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadSequenceNumber);

    Bytes no_sentinel = spdp_like_list();
    no_sentinel.resize(no_sentinel.size() - 4);
    d = header();
    submessage(d, 0x15, 0x04, data_body(1, no_sentinel));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadParameterList);

    Bytes overrun;
    param(overrun, 0x0062, cdr_string("name"));
    overrun[2] = 200;  // the parameter claims more than the list holds
    auto s = sentinel();
    overrun.insert(overrun.end(), s.begin(), s.end());
    d = header();
    submessage(d, 0x15, 0x04, data_body(1, overrun));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadParameterList);
}

TEST(RtpsGuard, RejectsMalformedParameterValuesFastDdsDecodes) {
    auto with = [](std::uint16_t pid, const Bytes& value) {
        Bytes pl;
        Bytes lease;
        put32(lease, 3);
        put32(lease, 0);
        param(pl, 0x0002, lease);  // without a lease an SPDP list is refused for that alone
        param(pl, pid, value);
        auto s = sentinel();
        pl.insert(pl.end(), s.begin(), s.end());
        Bytes d = header();
        submessage(d, 0x15, 0x04, data_body(1, pl));
        return check(d).defect;
    };
    Bytes unterminated;
    put32(unterminated, 4);
    unterminated.insert(unterminated.end(), {'a', 'b', 'c', 'd'});
    EXPECT_EQ(with(0x0062, unterminated), RtpsDefect::BadParameter);  // entity name without NUL
    EXPECT_EQ(with(0x0062, cdr_string("ok")), RtpsDefect::None);

    Bytes props;
    put32(props, 0x10000000);  // 268 million properties in a few bytes
    EXPECT_EQ(with(0x0059, props), RtpsDefect::BadParameter);

    Bytes partitions;
    put32(partitions, 2);  // two partitions, one present
    auto part = cdr_string("tritonz/rov");
    partitions.insert(partitions.end(), part.begin(), part.end());
    EXPECT_EQ(with(0x0029, partitions), RtpsDefect::BadParameter);

    Bytes user_data;
    put32(user_data, 64);  // 64 octets claimed, 4 present
    put32(user_data, 0);
    EXPECT_EQ(with(0x002c, user_data), RtpsDefect::BadParameter);

    EXPECT_EQ(with(0x0032, Bytes(20, 0)), RtpsDefect::BadParameter);  // a locator is 24 bytes
    EXPECT_EQ(with(0x0032, Bytes(24, 0)), RtpsDefect::None);
    EXPECT_EQ(with(0x8123, Bytes(3, 0)), RtpsDefect::None);  // vendor-specific: length only

    // DDS Security's discovery parameters (found when the secure profile's SPDP was dropped):
    // 0x1005 is the participant's security info, two masks, not a token as 0x1001/0x1002/0x1006.
    EXPECT_EQ(with(0x1005, Bytes(8, 0)), RtpsDefect::None);
    EXPECT_EQ(with(0x1004, Bytes(8, 0)), RtpsDefect::None);
    EXPECT_EQ(with(0x1005, Bytes(4, 0)), RtpsDefect::BadParameter);
    Bytes token = cdr_string("DDS:Auth:PKI-DH:1.0");
    put32(token, 1);  // one property
    for (const auto& s : {cdr_string("dds.cert.sn"), cdr_string("CN=vehicle")}) token.insert(token.end(), s.begin(), s.end());
    put32(token, 0);  // no binary properties
    EXPECT_EQ(with(0x1001, token), RtpsDefect::None);
    EXPECT_EQ(with(0x1006, token), RtpsDefect::None);
    token.resize(token.size() - 4);
    EXPECT_EQ(with(0x1002, token), RtpsDefect::BadParameter);  // the binary count cut off
}

// Found by the fuzzer: Fast DDS takes a discovery payload as a parameter list whenever the
// encapsulation's second byte says PL_CDR (0xff03 included), and a property sequence count
// unchecked there made it allocate 60 GB. The guard reads the encapsulation as Fast DDS does.
TEST(RtpsGuard, ReadsDiscoveryPayloadsAsFastDdsDoes) {
    Bytes props;
    put32(props, 0x01000000);  // 16 million properties in 4 bytes
    Bytes pl;
    param(pl, 0x0059, props);
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    Bytes d = header(0x01, 0x10);
    Bytes body = data_body(1, pl);
    body[20] = 0xff;  // encapsulation 0xff03
    submessage(d, 0x15, 0x04, body);
    EXPECT_EQ(check(d).defect, RtpsDefect::BadParameter);

    // A user sample that happens to start like a parameter list is not discovery data.
    Bytes user = data_body(1, pl);
    user[11] = 0x02;  // writer entity 0x00010002: a user writer, not SPDP
    d = header();
    submessage(d, 0x15, 0x04, user);
    EXPECT_TRUE(check(d).ok());
}

Bytes data_frag_body(std::uint32_t first, std::uint16_t count, std::uint16_t size, std::uint32_t sample,
                     std::size_t payload) {
    Bytes b;
    put16(b, 0);
    put16(b, 28);
    put_entity(b, 0);
    put_entity(b, 0x00000102);
    put_sn(b, 7);
    put32(b, first);
    put16(b, count);
    put16(b, size);
    put32(b, sample);
    b.resize(b.size() + payload, 0x55);
    return b;
}

// The guard's verdict on a DATA_FRAG of a user writer with these numbers and payload bytes.
RtpsDefect frag(std::uint32_t first, std::uint16_t count, std::uint16_t size, std::uint32_t sample, std::size_t payload) {
    Bytes d = header();
    submessage(d, 0x16, 0, data_frag_body(first, count, size, sample, payload));
    return check(d).defect;
}

TEST(RtpsGuard, DataFragMustDescribeARealFragmentOfABoundedSample) {
    EXPECT_EQ(frag(1, 1, 1000, 2500, 1000), RtpsDefect::None);
    EXPECT_EQ(frag(3, 1, 1000, 2500, 500), RtpsDefect::None);  // the short last fragment
    EXPECT_EQ(frag(1, 1, 0, 2500, 0), RtpsDefect::BadFragment);
    EXPECT_EQ(frag(0, 1, 1000, 2500, 1000), RtpsDefect::BadFragment);
    EXPECT_EQ(frag(4, 1, 1000, 2500, 100), RtpsDefect::BadFragment);   // starts past the sample
    EXPECT_EQ(frag(3, 1, 1000, 2500, 1000), RtpsDefect::BadFragment);  // runs past the sample
    EXPECT_EQ(frag(1, 1, 1000, 2500, 2000), RtpsDefect::BadFragment);  // more than one fragment's bytes
    EXPECT_EQ(frag(1, 1, 1000, 0x7fffffff, 1000), RtpsDefect::SampleTooLarge);
    EXPECT_EQ(frag(1, 1, 1000, 2500, 0), RtpsDefect::BadFragment);  // no payload: Fast DDS's bad free
}

// Found by the flood test: a DATA from writer ENTITYID_UNKNOWN aborted propulsion (Fast DDS's
// exclusive-ownership reader asserts its writer is matched).
TEST(RtpsGuard, RejectsDataAndHeartbeatsFromTheUnknownWriter) {
    Bytes body = data_frag_body(1, 1, 1000, 2500, 1000);
    body[8] = body[9] = body[10] = body[11] = 0;  // writer 0x00000000
    Bytes d = header();
    submessage(d, 0x16, 0, body);
    EXPECT_EQ(check(d).defect, RtpsDefect::UnknownWriter);
    Bytes hb(4, 0);  // reader unknown is fine
    put_entity(hb, 0);  // writer unknown is not
    put_sn(hb, 1);
    put_sn(hb, 1);
    put32(hb, 1);
    d = header();
    submessage(d, 0x07, 0, hb);
    EXPECT_EQ(check(d).defect, RtpsDefect::UnknownWriter);
}

TEST(RtpsGuard, HeartbeatsAckNacksAndGapsNeedValidSequenceNumbersAndSets) {
    auto heartbeat = [](std::int64_t first, std::int64_t last) {
        Bytes body(4, 0);
        put_entity(body, 0x102);
        put_sn(body, first);
        put_sn(body, last);
        put32(body, 1);
        Bytes d = header();
        submessage(d, 0x07, 0, body);
        return check(d).defect;
    };
    EXPECT_EQ(heartbeat(1, 0), RtpsDefect::None);  // nothing written yet
    EXPECT_EQ(heartbeat(1, 10), RtpsDefect::None);
    EXPECT_EQ(heartbeat(0, 10), RtpsDefect::BadSequenceNumber);
    EXPECT_EQ(heartbeat(10, 5), RtpsDefect::BadSequenceNumber);

    auto acknack = [](std::int64_t base, std::uint32_t bits, std::size_t words) {
        Bytes body(8, 0);
        put_sn(body, base);
        put32(body, bits);
        for (std::size_t i = 0; i < words; ++i) put32(body, 0xffffffff);
        put32(body, 3);
        Bytes d = header();
        submessage(d, 0x06, 0, body);
        return check(d).defect;
    };
    EXPECT_EQ(acknack(5, 64, 2), RtpsDefect::None);
    EXPECT_EQ(acknack(1, 0, 0), RtpsDefect::None);
    EXPECT_EQ(acknack(5, 257, 9), RtpsDefect::BadSequenceSet);
    EXPECT_EQ(acknack(5, 256, 2), RtpsDefect::BadSequenceSet);  // bitmap shorter than its bits
    EXPECT_EQ(acknack(-5, 0, 0), RtpsDefect::BadSequenceSet);

    auto gap = [](std::int64_t start, std::int64_t base) {
        Bytes body(4, 0);
        put_entity(body, 0x102);
        put_sn(body, start);
        put_sn(body, base);
        put32(body, 0);
        Bytes d = header();
        submessage(d, 0x08, 0, body);
        return check(d).defect;
    };
    EXPECT_EQ(gap(3, 5), RtpsDefect::None);
    EXPECT_EQ(gap(0, 5), RtpsDefect::BadSequenceNumber);
    EXPECT_EQ(gap(3, 0), RtpsDefect::BadSequenceSet);
}

// Every datagram recorded from the running stack (Fast DDS services and the CLI, and Cyclone
// DDS's ddsperf on the same domain) is valid traffic and must pass untouched.
TEST(RtpsGuard, EveryRecordedDatagramPasses) {
    const std::filesystem::path corpus = std::filesystem::path(TRITONZ_SOURCE_DIR) / "tests/fuzz/corpus";
    ASSERT_TRUE(std::filesystem::is_directory(corpus)) << corpus;
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(entry.path(), std::ios::binary);
        const Bytes d{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        const auto v = check(d);
        EXPECT_TRUE(v.ok()) << entry.path().filename() << ": " << v.describe();
        ++files;
    }
    EXPECT_GE(files, 20);
}

TEST(RtpsGuard, AnAnnouncementGivesItsParticipantsPrefixAndUnicastLocators) {
    Bytes pl;
    Bytes locator;
    put32(locator, 1);      // UDPv4
    put32(locator, 7412);   // port
    for (int i = 0; i < 12; ++i) locator.push_back(0);
    for (int octet : {192, 168, 2, 2}) locator.push_back(static_cast<std::uint8_t>(octet));
    param(pl, 0x0032, locator);  // metatraffic unicast
    Bytes shm = locator;
    shm[0] = 16;  // a shared-memory locator: not a UDP destination
    param(pl, 0x0031, shm);
    auto rest = spdp_like_list();
    pl.insert(pl.end(), rest.begin(), rest.end());
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, pl));
    ASSERT_TRUE(check(d).ok());
    const auto a = announced_participant(d.data(), d.size());
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->prefix[0], 0xa0);
    EXPECT_EQ(a->prefix[11], 0xab);
    ASSERT_EQ(a->unicast.size(), 1u);
    EXPECT_EQ(a->unicast[0].first, (std::array<std::uint8_t, 4>{192, 168, 2, 2}));
    EXPECT_EQ(a->unicast[0].second, 7412u);
    // Not an announcement: nothing.
    EXPECT_FALSE(announced_participant(header().data(), header().size()).has_value());
}

// Fast DDS's own announcements, as recorded: each gives a unicast locator on a DDS port.
TEST(RtpsGuard, RecordedAnnouncementsGiveTheirUnicastLocators) {
    const std::filesystem::path corpus = std::filesystem::path(TRITONZ_SOURCE_DIR) / "tests/fuzz/corpus";
    int announcements = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(entry.path(), std::ios::binary);
        const Bytes d{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        if (!check(d).ok() || !announces_participant(d.data(), d.size())) continue;
        const auto a = announced_participant(d.data(), d.size());
        if (!a) continue;  // fragmented
        ++announcements;
        EXPECT_FALSE(a->unicast.empty()) << entry.path().filename();
        for (const auto& [address, port] : a->unicast) {
            EXPECT_GE(port, 7400u) << entry.path().filename();
        }
    }
    EXPECT_GE(announcements, 1);
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

Bytes heartbeat_datagram(std::uint32_t writer, std::int64_t first, std::int64_t last) {
    Bytes body;
    put_entity(body, 0);
    put_entity(body, writer);
    put_sn(body, first);
    put_sn(body, last);
    put32(body, 1);
    Bytes d = header();
    submessage(d, 0x07, 0, body);
    return d;
}

Bytes data_datagram(std::uint32_t writer, std::int64_t sn) {
    Bytes body;
    put16(body, 0);
    put16(body, 16);
    put_entity(body, 0);
    put_entity(body, writer);
    put_sn(body, sn);
    body.insert(body.end(), {0x00, 0x01, 0x00, 0x00, 1, 2, 3, 4});  // CDR_LE, four bytes
    Bytes d = header();
    submessage(d, 0x15, 0x04, body);
    return d;
}

using std::chrono::seconds;

// The hang the fuzzer found: a HEARTBEAT with firstSN 2^40 from a matched writer had a Fast DDS
// reader step 2^40 times. The tracker bounds what one datagram may move a writer's numbers.
TEST(RtpsSequenceTracker, BoundsHowFarOneDatagramMovesAWritersSequenceNumbers) {
    RtpsSequenceTracker t;
    const auto t0 = std::chrono::steady_clock::time_point{} + seconds(1000);
    auto check = [&](const Bytes& d, std::chrono::steady_clock::time_point now) {
        EXPECT_TRUE(check_rtps_datagram(d.data(), d.size()).ok());
        return t.check(d.data(), d.size(), now).defect;
    };
    EXPECT_EQ(check(heartbeat_datagram(0x102, 1, 500), t0), RtpsDefect::None);
    EXPECT_EQ(check(data_datagram(0x102, 501), t0), RtpsDefect::None);
    EXPECT_EQ(check(heartbeat_datagram(0x102, 400, 600), t0 + seconds(1)), RtpsDefect::None);
    // The forged one: 2^40 from the same writer.
    EXPECT_EQ(check(heartbeat_datagram(0x102, std::int64_t{1} << 40, std::int64_t{1} << 40), t0 + seconds(1)),
              RtpsDefect::SequenceJump);
    // A jump within the bound is a writer that wrote fast: allowed, and it moves the bound.
    EXPECT_EQ(check(heartbeat_datagram(0x102, 60000, 60000), t0 + seconds(2)), RtpsDefect::None);
    EXPECT_EQ(check(heartbeat_datagram(0x102, 120000, 120000), t0 + seconds(2)), RtpsDefect::None);
    EXPECT_EQ(check(data_datagram(0x102, 120000 + (1 << 17)), t0 + seconds(2)), RtpsDefect::SequenceJump);

    // First sight of another writer: up to 2^24.
    EXPECT_EQ(check(heartbeat_datagram(0x202, 1 << 20, 1 << 20), t0), RtpsDefect::None);
    EXPECT_EQ(check(heartbeat_datagram(0x302, std::int64_t{1} << 30, std::int64_t{1} << 30), t0),
              RtpsDefect::SequenceJump);
    // DATA from an unknown writer past the bound passes (a long-running writer first seen) but
    // does not vouch for a later heartbeat.
    EXPECT_EQ(check(data_datagram(0x402, std::int64_t{1} << 30), t0), RtpsDefect::None);
    EXPECT_EQ(check(heartbeat_datagram(0x402, std::int64_t{1} << 30, std::int64_t{1} << 30), t0),
              RtpsDefect::SequenceJump);

    // Found by the fuzzer: lastSN INT64_MAX once overflowed the tracker's lastSN + 1 (UBSan).
    EXPECT_EQ(check(heartbeat_datagram(0x502, INT64_MAX, INT64_MAX), t0), RtpsDefect::SequenceJump);

    // A writer silent for 30 s is forgotten: a reader cut off by the tether rejoins.
    EXPECT_EQ(check(heartbeat_datagram(0x102, 2000000, 2000000), t0 + seconds(40)), RtpsDefect::None);
    EXPECT_EQ(t.writers_known(), 2u);
}

}  // namespace
}  // namespace tritonz

// Issue 21: the ways around the guard found from outside, each closed.
namespace tritonz {
namespace {

// An SPDP list whose last property is PID_PERSISTENCE_GUID with a value that has no NUL: Fast
// DDS 2.9.1 stores it in an exactly sized buffer and get_persistence_guid runs strlen past it.
Bytes unterminated_persistence_guid_list() {
    Bytes props;
    put32(props, 1);
    auto name = cdr_string("PID_PERSISTENCE_GUID");
    props.insert(props.end(), name.begin(), name.end());
    put32(props, 8);
    props.insert(props.end(), {'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'});
    put32(props, 0);
    Bytes pl;
    param(pl, 0x0050, Bytes(16, 0xab));
    param(pl, 0x0059, props);
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    return pl;
}

// The serialized sample (encapsulation PL_CDR_LE, then the list) as SPDP's DATA_FRAGs carry it.
Bytes serialized_list(const Bytes& pl) {
    Bytes b{0x00, 0x03, 0x00, 0x00};
    b.insert(b.end(), pl.begin(), pl.end());
    return b;
}

Bytes discovery_frag(std::uint32_t writer, std::int64_t sn, std::uint32_t first, std::uint16_t count,
                     std::uint16_t size, const Bytes& sample) {
    Bytes b;
    put16(b, 0);
    put16(b, 28);
    put_entity(b, (writer & 0xffffff00) | 0xc7);  // the matching builtin reader
    put_entity(b, writer);
    put_sn(b, sn);
    put32(b, first);
    put16(b, count);
    put16(b, size);
    put32(b, static_cast<std::uint32_t>(sample.size()));
    const std::size_t start = (first - 1) * size;
    const std::size_t end = std::min(sample.size(), start + std::size_t{count} * size);
    b.insert(b.end(), sample.begin() + static_cast<std::ptrdiff_t>(start), sample.begin() + static_cast<std::ptrdiff_t>(end));
    pad4(b);
    Bytes d = header();
    submessage(d, 0x16, 0, b);
    return d;
}

TEST(RtpsGuard, ChecksADiscoverySampleInADataFragAsInAData) {
    const Bytes bad = unterminated_persistence_guid_list();
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, bad));
    EXPECT_EQ(check(d).defect, RtpsDefect::BadParameter);

    const Bytes sample = serialized_list(bad);
    const auto size = static_cast<std::uint16_t>(sample.size());
    // The walk-around of issue 21: the same payload as a DATA_FRAG of one fragment.
    EXPECT_EQ(check(discovery_frag(0x000100c2, 1, 1, 1, size, sample)).defect, RtpsDefect::BadParameter);
    // Every discovery writer, plain and secure.
    for (std::uint32_t writer : {0x000003c2u, 0x000004c2u, 0xff0101c2u, 0xff0003c2u, 0xff0004c2u}) {
        EXPECT_EQ(check(discovery_frag(writer, 1, 1, 1, size, sample)).defect, RtpsDefect::BadParameter) << writer;
    }
    // A well-formed one in one fragment passes.
    const Bytes good = serialized_list(spdp_like_list());
    EXPECT_TRUE(check(discovery_frag(0x000100c2, 1, 1, 1, static_cast<std::uint16_t>(good.size()), good)).ok());
    // Split over several fragments, neither half is let in: the guard cannot check it whole.
    EXPECT_EQ(check(discovery_frag(0x000100c2, 1, 1, 1, 32, sample)).defect, RtpsDefect::FragmentedDiscovery);
    EXPECT_EQ(check(discovery_frag(0x000100c2, 1, 2, 1, 32, sample)).defect, RtpsDefect::FragmentedDiscovery);
    EXPECT_EQ(check(discovery_frag(0x000100c2, 1, 1, 1, 32, good)).defect, RtpsDefect::FragmentedDiscovery);
    // A user writer's fragments are not discovery data.
    EXPECT_TRUE(check(discovery_frag(0x00000102, 1, 1, 1, 32, sample)).ok());
}

TEST(RtpsGuard, ADataFragCarriesEveryByteItClaims) {
    EXPECT_EQ(frag(1, 2, 1000, 2500, 2000), RtpsDefect::None);
    EXPECT_EQ(frag(1, 2, 1000, 2500, 1500), RtpsDefect::BadFragment);  // two fragments claimed, one and a half sent
    EXPECT_EQ(frag(3, 1, 1000, 2500, 100), RtpsDefect::BadFragment);   // the last fragment is 500 bytes
}

// An SPDP announcement with a GUID and no lease at all.
Bytes spdp_without_lease() {
    Bytes pl;
    param(pl, 0x0050, Bytes(16, 0xab));
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, pl));
    return d;
}

TEST(RtpsGuard, AnSpdpLeaseShorterThanASecondIsRefused) {
    auto spdp_with_lease = [](std::int32_t whole_seconds, std::uint32_t fraction, std::uint32_t writer) {
        Bytes lease;
        put32(lease, static_cast<std::uint32_t>(whole_seconds));
        put32(lease, fraction);
        Bytes pl;
        param(pl, 0x0050, Bytes(16, 0xab));
        param(pl, 0x0002, lease);
        auto s = sentinel();
        pl.insert(pl.end(), s.begin(), s.end());
        Bytes body = data_body(1, pl);
        for (int i = 0; i < 4; ++i) body[8 + i] = static_cast<std::uint8_t>(writer >> (24 - 8 * i));
        Bytes d = header();
        submessage(d, 0x15, 0x04, body);
        return check(d).defect;
    };
    EXPECT_EQ(spdp_with_lease(3, 0, 0x000100c2), RtpsDefect::None);   // the lan profile's
    EXPECT_EQ(spdp_with_lease(1, 0, 0x000100c2), RtpsDefect::None);
    EXPECT_EQ(spdp_with_lease(0, 0x80000000u, 0x000100c2), RtpsDefect::ShortLease);  // 0.5 s
    EXPECT_EQ(spdp_with_lease(0, 0, 0xff0101c2), RtpsDefect::ShortLease);
    EXPECT_EQ(spdp_with_lease(-1, 0, 0x000100c2), RtpsDefect::ShortLease);
    EXPECT_EQ(spdp_with_lease(0x7fffffff, 0xffffffffu, 0x000100c2), RtpsDefect::None);  // infinite
    EXPECT_EQ(spdp_with_lease(0, 0, 0x000003c2), RtpsDefect::None);  // SEDP has no participant lease

    // Found by the fuzzer (the get_persistence_guid over-read it kept reporting): an SPDP list
    // with no lease at all, which Fast DDS 2.9.1 takes as 0, so its event thread removed the new
    // proxy while discovery walked it. And of two leases, Fast DDS keeps the last.
    EXPECT_EQ(check(spdp_without_lease()).defect, RtpsDefect::ShortLease);
    auto s = sentinel();
    Bytes two;
    for (std::uint32_t sec : {10u, 0u}) {
        Bytes lease;
        put32(lease, sec);
        put32(lease, 0);
        param(two, 0x0002, lease);
    }
    two.insert(two.end(), s.begin(), s.end());
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, two));
    EXPECT_EQ(check(d).defect, RtpsDefect::ShortLease);
    // A serialized key (K flag, no D) is not an announcement: a departing participant's.
    Bytes key_only;
    param(key_only, 0x0050, Bytes(16, 0xab));
    key_only.insert(key_only.end(), s.begin(), s.end());
    d = header();
    submessage(d, 0x15, 0x08, data_body(1, key_only));
    EXPECT_TRUE(check(d).ok());
}

TEST(RtpsGuard, TellsAParticipantAnnouncementFromOtherTraffic) {
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, spdp_like_list()));
    EXPECT_TRUE(announces_participant(d.data(), d.size()));
    const Bytes good = serialized_list(spdp_like_list());
    d = discovery_frag(0xff0101c2, 1, 1, 1, static_cast<std::uint16_t>(good.size()), good);
    EXPECT_TRUE(announces_participant(d.data(), d.size()));
    d = discovery_frag(0x000003c2, 1, 1, 1, static_cast<std::uint16_t>(good.size()), good);
    EXPECT_FALSE(announces_participant(d.data(), d.size()));
    d = data_datagram(0x102, 5);
    EXPECT_FALSE(announces_participant(d.data(), d.size()));
}

// Issue 21, item 2: the tracker looked at the first 32 writer-bearing submessages only.
TEST(RtpsSequenceTracker, ChecksEverySubmessageOfADatagram) {
    RtpsSequenceTracker t;
    const auto t0 = std::chrono::steady_clock::time_point{} + seconds(1000);
    const Bytes alone = heartbeat_datagram(0x102, std::int64_t{1} << 40, std::int64_t{1} << 40);
    EXPECT_EQ(t.check(alone.data(), alone.size(), t0).defect, RtpsDefect::SequenceJump);
    for (int before : {32, 33, 200}) {
        Bytes d = header();
        for (int i = 0; i < before; ++i) {
            const Bytes one = data_datagram(0x202, i + 1);
            d.insert(d.end(), one.begin() + 20, one.end());
        }
        d.insert(d.end(), alone.begin() + 20, alone.end());
        ASSERT_TRUE(check_rtps_datagram(d.data(), d.size()).ok());
        const auto v = t.check(d.data(), d.size(), t0);
        EXPECT_EQ(v.defect, RtpsDefect::SequenceJump) << before << " submessages before it";
        EXPECT_EQ(v.offset, 20u + 32u * static_cast<std::uint32_t>(before)) << before;
    }
    // Nothing of a dropped datagram is recorded.
    EXPECT_EQ(t.writers_known(), 0u);
}

Bytes fragment_of(std::int64_t sn, std::uint32_t first, std::uint16_t size, std::uint32_t sample) {
    Bytes body = data_frag_body(first, 1, size, sample, std::min<std::size_t>(size, sample - (first - 1) * size));
    for (int i = 0; i < 4; ++i) {  // writerSN's low word, little endian
        body[static_cast<std::size_t>(16 + i)] = static_cast<std::uint8_t>(sn >> (8 * i));
    }
    pad4(body);
    Bytes d = header();
    submessage(d, 0x16, 0, body);
    return d;
}

// Fast DDS reassembles by the first fragment's sizes and copies the last fragment by them: a
// later fragment of the same sample with a smaller fragment size was read past the datagram.
TEST(RtpsFragmentTracker, AFragmentMustKeepItsSamplesSizes) {
    RtpsFragmentTracker t;
    const auto t0 = std::chrono::steady_clock::time_point{} + seconds(1000);
    auto check = [&](const Bytes& d, std::chrono::steady_clock::time_point now) {
        EXPECT_TRUE(check_rtps_datagram(d.data(), d.size()).ok());
        return t.check(d.data(), d.size(), now).defect;
    };
    EXPECT_EQ(check(fragment_of(7, 1, 1000, 2500), t0), RtpsDefect::None);
    EXPECT_EQ(check(fragment_of(7, 2, 1000, 2500), t0), RtpsDefect::None);
    EXPECT_EQ(check(fragment_of(7, 3, 100, 2500), t0), RtpsDefect::FragmentMismatch);   // another fragment size
    EXPECT_EQ(check(fragment_of(7, 3, 1000, 3000), t0), RtpsDefect::FragmentMismatch);  // another sample size
    EXPECT_EQ(check(fragment_of(7, 3, 1000, 2500), t0), RtpsDefect::None);
    EXPECT_EQ(check(fragment_of(8, 1, 500, 800), t0), RtpsDefect::None);  // the next sample has its own
    EXPECT_EQ(t.samples_known(), 2u);
    // A sample left unfinished for 30 s is forgotten.
    EXPECT_EQ(check(fragment_of(7, 1, 100, 2500), t0 + seconds(31)), RtpsDefect::None);
    // Bounded: a flood of samples keeps the table at its size.
    for (std::int64_t sn = 100; sn < 100 + 2 * static_cast<std::int64_t>(RtpsFragmentTracker::kMaxSamples); ++sn) {
        const Bytes d = fragment_of(sn, 1, 1000, 2500);
        t.check(d.data(), d.size(), t0 + seconds(40));
    }
    EXPECT_EQ(t.samples_known(), RtpsFragmentTracker::kMaxSamples);
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

// A handshake request as the participant stateless message writer sends it (DDS Security 7.4.3):
// plain CDR, 96 bytes of identities and GUIDs, a class id, DataHolders.
Bytes handshake_sample(std::uint32_t holders, std::uint32_t binary_name_length) {
    Bytes b{0x00, 0x01, 0x00, 0x00};  // CDR_LE
    b.resize(b.size() + 96, 0x11);
    auto append = [&](const Bytes& x) { b.insert(b.end(), x.begin(), x.end()); };
    append(cdr_string("dds.sec.auth"));
    put32(b, holders);
    append(cdr_string("DDS:Auth:PKI-DH:1.0+Req"));
    put32(b, 1);
    append(cdr_string("c.dsign_algo"));
    append(cdr_string("ECDSA-SHA256"));
    put32(b, 1);
    put32(b, binary_name_length);
    b.insert(b.end(), {'c', '.', 'i', 'd', 0});
    pad4(b);
    put32(b, 4);
    b.insert(b.end(), {1, 2, 3, 4});
    return b;
}

Bytes stateless_data(const Bytes& sample, std::uint32_t writer = 0x000201c3) {
    Bytes body;
    put16(body, 0);
    put16(body, 16);
    put_entity(body, 0x000201c4);
    put_entity(body, writer);
    put_sn(body, 1);
    body.insert(body.end(), sample.begin(), sample.end());
    Bytes d = header();
    submessage(d, 0x15, 0x04, body);
    return d;
}

// The destination_participant_guid of a handshake message: what the transport routes it by.
TEST(RtpsGuard, NamesTheParticipantAHandshakeMessageIsFor) {
    const auto addressed = [](std::uint8_t id) {
        Bytes b = handshake_sample(1, 5);
        std::fill(b.begin() + 4 + 48, b.begin() + 4 + 64, std::uint8_t{0});
        if (id != 0) std::fill(b.begin() + 4 + 48, b.begin() + 4 + 60, id);
        return b;
    };
    const Bytes to_b = stateless_data(addressed(0xbb));
    ASSERT_TRUE(check(to_b).ok());
    GuidPrefix b_prefix;
    b_prefix.fill(0xbb);
    EXPECT_EQ(handshake_addressee(to_b.data(), to_b.size()), b_prefix);
    const Bytes to_all = stateless_data(addressed(0));  // GUID_UNKNOWN: for every participant
    EXPECT_EQ(handshake_addressee(to_all.data(), to_all.size()), std::nullopt);
    // Two messages for two participants in one datagram: neither alone.
    Bytes two = to_b;
    const Bytes to_c = stateless_data(addressed(0xcc));
    two.insert(two.end(), to_c.begin() + 20, to_c.end());
    ASSERT_TRUE(check(two).ok());
    EXPECT_EQ(handshake_addressee(two.data(), two.size()), std::nullopt);
    const Bytes sample = addressed(0xbb);
    const Bytes frag = discovery_frag(0x000201c3, 1, 1, 1, static_cast<std::uint16_t>(sample.size()), sample);
    EXPECT_EQ(handshake_addressee(frag.data(), frag.size()), std::nullopt);
    const Bytes user = data_datagram(0x102, 5);
    EXPECT_EQ(handshake_addressee(user.data(), user.size()), std::nullopt);
}

// CVE-2025-62599/-62600/-62601 by the handshake's path: DataHolder counts and lengths that Fast
// DDS 2.9.1 reads unchecked, reachable from any peer that announced an identity token.
TEST(RtpsGuard, ChecksTheAuthenticationHandshakesCountsAndStrings) {
    EXPECT_TRUE(check(stateless_data(handshake_sample(1, 5))).ok());
    EXPECT_EQ(check(stateless_data(handshake_sample(0x10000000, 5))).defect, RtpsDefect::BadSecurityMessage);
    EXPECT_EQ(check(stateless_data(handshake_sample(1, 0xfffffd94))).defect, RtpsDefect::BadSecurityMessage);
    EXPECT_EQ(check(stateless_data(handshake_sample(1, 4))).defect, RtpsDefect::BadSecurityMessage);  // no NUL
    Bytes cut = handshake_sample(1, 5);
    cut.resize(60);  // inside the 96-byte fixed part
    EXPECT_EQ(check(stateless_data(cut)).defect, RtpsDefect::BadSecurityMessage);
    // The same in a DATA_FRAG: whole in one, it is checked; split, it is dropped.
    const Bytes bad = handshake_sample(0x10000000, 5);
    EXPECT_EQ(check(discovery_frag(0x000201c3, 1, 1, 1, static_cast<std::uint16_t>(bad.size()), bad)).defect,
              RtpsDefect::BadSecurityMessage);
    const Bytes good = handshake_sample(1, 5);
    EXPECT_TRUE(check(discovery_frag(0x000201c3, 1, 1, 1, static_cast<std::uint16_t>(good.size()), good)).ok());
    EXPECT_EQ(check(discovery_frag(0x000201c3, 1, 1, 1, 64, good)).defect, RtpsDefect::FragmentedDiscovery);
}

TEST(RtpsGuard, CryptoTokensOnlyComeProtected) {
    EXPECT_EQ(check(stateless_data(handshake_sample(1, 5), 0xff0202c3)).defect, RtpsDefect::UnprotectedSecureMessage);
    const Bytes good = handshake_sample(1, 5);
    EXPECT_EQ(check(discovery_frag(0xff0202c3, 1, 1, 1, static_cast<std::uint16_t>(good.size()), good)).defect,
              RtpsDefect::UnprotectedSecureMessage);
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

// The shapes a secure vehicle receives (captured from tritonz-sim, -propulsion and a status with
// keys), and what an outsider without keys could still send it.
TEST(RtpsGuard, ASecureParticipantTakesOnlyProtectedTrafficAndTheHandshake) {
    auto protected_only = [](const Bytes& d) {
        EXPECT_TRUE(check(d).ok()) << check(d).describe();
        return check_protected_only(d.data(), d.size()).defect;
    };
    Bytes ts;
    put32(ts, 100);
    put32(ts, 0);
    Bytes dst(12, 0x22);
    Bytes sec(24, 0x33);

    Bytes spdp = header();  // TS DATA(SPDP) STAT
    submessage(spdp, 0x09, 0, ts);
    submessage(spdp, 0x15, 0x04, data_body(1, spdp_like_list()));
    submessage(spdp, 0x80, 0, statistics_body());
    EXPECT_EQ(protected_only(spdp), RtpsDefect::None);
    Bytes handshake = header();  // DST TS DATA(stateless)
    submessage(handshake, 0x0e, 0, dst);
    submessage(handshake, 0x09, 0, ts);
    const Bytes hs = stateless_data(handshake_sample(1, 5));
    handshake.insert(handshake.end(), hs.begin() + 20, hs.end());
    EXPECT_EQ(protected_only(handshake), RtpsDefect::None);
    Bytes wrapped = header();  // SRTPS_PREFIX DST HEARTBEAT(SEDP) SRTPS_POSTFIX STAT
    submessage(wrapped, 0x33, 0, sec);
    submessage(wrapped, 0x0e, 0, dst);
    const Bytes hb = heartbeat_datagram(0x000003c2, 1, 3);
    wrapped.insert(wrapped.end(), hb.begin() + 20, hb.end());
    submessage(wrapped, 0x34, 0, Bytes(20, 0x44));
    submessage(wrapped, 0x80, 0, statistics_body());
    EXPECT_EQ(protected_only(wrapped), RtpsDefect::None);
    Bytes encrypted = header();  // DST SEC_PREFIX SEC_BODY SEC_POSTFIX
    submessage(encrypted, 0x0e, 0, dst);
    submessage(encrypted, 0x31, 0, sec);
    submessage(encrypted, 0x30, 0, Bytes(64, 0x55));
    submessage(encrypted, 0x32, 0, Bytes(20, 0x44));
    EXPECT_EQ(protected_only(encrypted), RtpsDefect::None);

    // In the clear, from a peer without keys: SEDP, a heartbeat, a user sample, a gap.
    EXPECT_EQ(protected_only(hb), RtpsDefect::Unprotected);
    EXPECT_EQ(protected_only(data_datagram(0x102, 5)), RtpsDefect::Unprotected);
    Bytes sedp = header();
    Bytes sedp_body = data_body(1, spdp_like_list());
    sedp_body[11] = 0xc2;
    sedp_body[10] = 0x03;
    sedp_body[9] = 0x00;  // writer 0x000003c2
    submessage(sedp, 0x15, 0x04, sedp_body);
    EXPECT_EQ(protected_only(sedp), RtpsDefect::Unprotected);
    // A clear submessage after the protected message has ended is not inside it.
    Bytes after = wrapped;
    after.insert(after.end(), hb.begin() + 20, hb.end());
    const auto v = check_protected_only(after.data(), after.size());
    EXPECT_EQ(v.defect, RtpsDefect::Unprotected);
    EXPECT_EQ(v.submessage_id, 0x07);
    // An SRTPS_PREFIX that is not the first submessage protects nothing: Fast DDS skips it and
    // parses what follows in the clear.
    Bytes late = header();
    submessage(late, 0x09, 0, ts);
    late.insert(late.end(), wrapped.begin() + 20, wrapped.end());
    const auto w = check_protected_only(late.data(), late.size());
    EXPECT_EQ(w.defect, RtpsDefect::Unprotected);
    EXPECT_EQ(w.submessage_id, 0x33);
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

// CVE-2025-62799: Fast DDS 2.9.1 writes a 4-byte index at each fragment's aligned start inside a
// buffer of exactly the sample's size.
TEST(RtpsGuard, RefusesFragmentLayoutsWhoseIndexWouldLandPastTheSample) {
    auto layout = [](std::uint16_t size, std::uint32_t sample) {
        Bytes d = header();
        submessage(d, 0x16, 0, data_frag_body(1, 1, size, sample, size));
        return check(d).defect;
    };
    EXPECT_EQ(layout(1000, 2004), RtpsDefect::None);         // last fragment 4 bytes at 2000
    EXPECT_EQ(layout(1000, 2003), RtpsDefect::BadFragment);  // 3 bytes: the index would end at 2004
    EXPECT_EQ(layout(999, 2001), RtpsDefect::BadFragment);   // last starts at 1998, aligned 2000
    EXPECT_EQ(layout(3, 9), RtpsDefect::BadFragment);        // fragments under 4 bytes
    EXPECT_EQ(layout(1000, 64000), RtpsDefect::None);
}

TEST(RtpsGuard, ChecksContentFilterAndDataSharingParameters) {
    auto sedp_with = [](std::uint16_t pid, const Bytes& value) {
        Bytes pl;
        param(pl, pid, value);
        auto s = sentinel();
        pl.insert(pl.end(), s.begin(), s.end());
        Bytes body = data_body(1, pl);
        body[9] = 0x00;
        body[10] = 0x04;  // writer 0x000004c2: SEDP subscriptions, where readers' filters travel
        Bytes d = header();
        submessage(d, 0x15, 0x04, body);
        return check(d).defect;
    };
    Bytes filter;
    for (const char* s : {"cft", "pilot/command", "DDSSQL", "surge > %0"}) {
        auto b = cdr_string(s);
        filter.insert(filter.end(), b.begin(), b.end());
    }
    put32(filter, 1);
    auto p0 = cdr_string("0.5");
    filter.insert(filter.end(), p0.begin(), p0.end());
    EXPECT_EQ(sedp_with(0x0035, filter), RtpsDefect::None);
    Bytes wrapped_length = filter;
    const std::size_t expression = 4 + 4 + 4 + 16 + 4 + 8;  // the fourth string's length field
    wrapped_length[expression] = 0xfc;
    wrapped_length[expression + 1] = wrapped_length[expression + 2] = wrapped_length[expression + 3] = 0xff;
    EXPECT_EQ(sedp_with(0x0035, wrapped_length), RtpsDefect::BadParameter);
    Bytes many = filter;
    many[many.size() - 12] = 0xff;  // the parameter count's low byte... of 0x000000ff parameters
    EXPECT_EQ(sedp_with(0x0035, many), RtpsDefect::BadParameter);

    Bytes sharing;
    put32(sharing, 1);
    put32(sharing, 7);
    put32(sharing, 0);
    EXPECT_EQ(sedp_with(0x8006, sharing), RtpsDefect::None);
    Bytes flood;
    put32(flood, 0x40000000);  // a billion domain ids in 4 bytes
    EXPECT_EQ(sedp_with(0x8006, flood), RtpsDefect::BadParameter);
}

}  // namespace
}  // namespace tritonz

// One shape per published Fast DDS parser fix that Debian's 2.9.1 lacks (docs/rtps-guard.md has
// the table). With TRITONZ_FUZZ_SEEDS_OUT=DIR each datagram is also written there, named after
// its row: tests/fuzz/run.sh seeds the fuzzer with them, so each shape reaches a real 2.9.1
// participant behind the guard in every fuzz run.
namespace tritonz {
namespace {

void expect_dropped(const std::string& row, const Bytes& d, RtpsDefect defect) {
    RtpsVerdict v = check(d);
    if (v.ok()) {
        RtpsSequenceTracker sequences;
        v = sequences.check(d.data(), d.size(), std::chrono::steady_clock::now());
    }
    EXPECT_EQ(v.defect, defect) << row << ": " << v.describe();
    if (const char* dir = std::getenv("TRITONZ_FUZZ_SEEDS_OUT")) {
        std::ofstream(std::filesystem::path(dir) / ("seed-" + row), std::ios::binary)
            .write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size()));
    }
}

Bytes spdp_datagram(const Bytes& parameters) {
    Bytes pl;
    Bytes lease;
    put32(lease, 3);
    put32(lease, 0);
    param(pl, 0x0050, Bytes(16, 0xab));
    param(pl, 0x0002, lease);
    pl.insert(pl.end(), parameters.begin(), parameters.end());
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    Bytes d = header();
    submessage(d, 0x15, 0x04, data_body(1, pl));
    return d;
}

Bytes sedp_subscription(const Bytes& parameters) {
    Bytes pl = parameters;
    auto s = sentinel();
    pl.insert(pl.end(), s.begin(), s.end());
    Bytes body = data_body(1, pl);
    body[9] = 0x00;
    body[10] = 0x04;  // writer 0x000004c2
    Bytes d = header();
    submessage(d, 0x15, 0x04, body);
    return d;
}

// An identity token (class id, properties, binary properties) with one binary property whose
// name length, value length and counts are given.
Bytes token(std::uint32_t properties, std::uint32_t binaries, std::uint32_t name_length, std::uint32_t value_length) {
    Bytes t = cdr_string("DDS:Auth:PKI-DH:1.0");
    put32(t, properties);
    for (const auto& s : {cdr_string("dds.cert.sn"), cdr_string("1")}) t.insert(t.end(), s.begin(), s.end());
    put32(t, binaries);
    put32(t, name_length);
    t.insert(t.end(), {'c', '.', 'i', 'd', 0});
    pad4(t);
    put32(t, value_length);
    t.insert(t.end(), {1, 2, 3, 4});
    Bytes p;
    param(p, 0x1001, t);
    return p;
}

TEST(RtpsGuardCves, EachPublishedParserFixHasItsShapeDropped) {
    // CVE-2024-28231 (and GHSA-9m2j, CVE-2025-65865): inline QoS running past the submessage, so
    // 2.9.1's payload size wraps to ~4 GiB.
    {
        Bytes body;
        put16(body, 0);
        put16(body, 16);
        put_entity(body, 0x000100c7);
        put_entity(body, 0x000100c2);
        put_sn(body, 1);
        put16(body, 0x0070);  // PID_KEY_HASH claiming 200 bytes
        put16(body, 200);
        body.resize(body.size() + 16, 0);
        Bytes d = header();
        submessage(d, 0x15, 0x06, body);
        expect_dropped("cve-2024-28231", d, RtpsDefect::BadParameterList);
    }
    // CVE-2023-50716 (GHSA-5m2f): DATA_FRAG with inline QoS and no payload: a bad free.
    {
        Bytes body = data_frag_body(1, 1, 1000, 2500, 0);
        put16(body, 0x0071);
        put16(body, 4);
        put32(body, 0);
        put16(body, 0x0001);
        put16(body, 0);
        Bytes d = header();
        submessage(d, 0x16, 0x02, body);
        expect_dropped("cve-2023-50716", d, RtpsDefect::BadFragment);
    }
    // CVE-2024-30258 / -30259: a token parameter shorter than what it holds.
    {
        Bytes t = token(1, 1, 5, 4);
        t[2] = 8;  // the parameter's length: 8 bytes of a token of about 60
        t[3] = 0;
        expect_dropped("cve-2024-30259", spdp_datagram(t), RtpsDefect::BadParameter);
        Bytes cut = token(1, 1, 5, 4);
        cut.resize(cut.size() - 8);  // what the count promises is not there
        cut[2] = static_cast<std::uint8_t>(cut.size() - 4);
        expect_dropped("cve-2024-30258", spdp_datagram(cut), RtpsDefect::BadParameter);
    }
    expect_dropped("cve-2025-62599", spdp_datagram(token(0x10000000, 1, 5, 4)), RtpsDefect::BadParameter);
    expect_dropped("cve-2025-62600", spdp_datagram(token(1, 0xc0000000, 5, 4)), RtpsDefect::BadParameter);
    expect_dropped("cve-2025-62601", spdp_datagram(token(1, 1, 0xfffffd94, 4)), RtpsDefect::BadParameter);
    expect_dropped("cve-2025-62602", spdp_datagram(token(1, 1, 5, 0xfffffff0)), RtpsDefect::BadParameter);
    expect_dropped("cve-2025-64098", spdp_datagram(token(1, 1, 5, 0x01000000)), RtpsDefect::BadParameter);
    expect_dropped("cve-2025-62603", stateless_data(handshake_sample(0x10000000, 5)), RtpsDefect::BadSecurityMessage);
    expect_dropped("cve-2025-62601-handshake", stateless_data(handshake_sample(1, 0xfffffd94)),
                   RtpsDefect::BadSecurityMessage);
    {
        Bytes d = header();
        submessage(d, 0x16, 0, data_frag_body(1, 1, 1000, 2003, 1000));
        expect_dropped("cve-2025-62799", d, RtpsDefect::BadFragment);
        d = header();
        submessage(d, 0x16, 0, data_frag_body(3, 1, 1000, 2500, 100));
        expect_dropped("cve-2026-22590", d, RtpsDefect::BadFragment);
    }
    {
        Bytes gap(4, 0);
        put_entity(gap, 0x102);
        put_sn(gap, 1);
        put_sn(gap, std::int64_t{1} << 40);
        put32(gap, 0);
        Bytes d = header();
        submessage(d, 0x08, 0, gap);
        expect_dropped("cve-2025-64438", d, RtpsDefect::SequenceJump);
        expect_dropped("cve-2025-65016", heartbeat_datagram(0x102, std::int64_t{1} << 40, std::int64_t{1} << 40),
                       RtpsDefect::SequenceJump);
    }
    {
        Bytes partition;
        put32(partition, 1);
        put32(partition, 8);
        partition.insert(partition.end(), {'t', 'r', 'i', 't', 'o', 'n', 'z', '/'});  // no NUL
        Bytes p;
        param(p, 0x0029, partition);
        expect_dropped("cve-2026-55063", sedp_subscription(p), RtpsDefect::BadParameter);
        Bytes representation;
        put32(representation, 0x7fffffff);
        p.clear();
        param(p, 0x0073, representation);
        expect_dropped("cve-2026-49861-representation", sedp_subscription(p), RtpsDefect::BadParameter);
        Bytes sharing;
        put32(sharing, 0x40000000);
        p.clear();
        param(p, 0x8006, sharing);
        expect_dropped("cve-2026-49861-datasharing", sedp_subscription(p), RtpsDefect::BadParameter);
        Bytes filter;
        for (const char* s : {"cft", "pilot/command", "DDSSQL"}) {
            auto b = cdr_string(s);
            filter.insert(filter.end(), b.begin(), b.end());
        }
        put32(filter, 0xfffffffc);  // the filter expression's length, wrapping
        put32(filter, 0);
        p.clear();
        param(p, 0x0035, filter);
        expect_dropped("pid-0035-filter-expression", sedp_subscription(p), RtpsDefect::BadParameter);
    }
    {
        const Bytes sample = serialized_list(unterminated_persistence_guid_list());
        expect_dropped("issue21-persistence-guid-data-frag",
                       discovery_frag(0x000100c2, 1, 1, 1, static_cast<std::uint16_t>(sample.size()), sample),
                       RtpsDefect::BadParameter);
        expect_dropped("pr4220-spdp-without-lease", spdp_without_lease(), RtpsDefect::ShortLease);
    }
    expect_dropped("cec0cf5d6c-clear-crypto-tokens", stateless_data(handshake_sample(1, 5), 0xff0202c3),
                   RtpsDefect::UnprotectedSecureMessage);
}

}  // namespace
}  // namespace tritonz
