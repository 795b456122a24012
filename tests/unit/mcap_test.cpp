// The MCAP writer against the specification's layout, byte for byte; the reader on whole, cut
// and damaged files; every type's schema and a round trip of every type.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "tritonz/recording/dive_directory.hpp"
#include "tritonz/recording/dive_recorder.hpp"
#include "tritonz/recording/idl_schemas.hpp"
#include "tritonz/recording/mcap.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/serialized_type.hpp"
#include "tritonz/runtime/topic_registry.hpp"

namespace tritonz::recording {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

std::uint64_t le(const Bytes& b, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
        v |= static_cast<std::uint64_t>(b.at(at + static_cast<std::size_t>(i))) << (8 * i);
    }
    return v;
}

std::uint32_t zlib_crc(const Bytes& b, std::size_t from, std::size_t to) {
    return static_cast<std::uint32_t>(::crc32(0, b.data() + from, static_cast<uInt>(to - from)));
}

std::string str_at(const Bytes& b, std::size_t& at) {
    const auto n = le(b, at, 4);
    std::string s(b.begin() + static_cast<std::ptrdiff_t>(at + 4), b.begin() + static_cast<std::ptrdiff_t>(at + 4 + n));
    at += 4 + n;
    return s;
}

struct Fixture {
    fs::path dir;
    Fixture() {
        dir = fs::temp_directory_path() / ("mcap_test_" + std::to_string(::getpid()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Fixture() { fs::remove_all(dir); }
};

Bytes read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

void write_file(const fs::path& p, const Bytes& b) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

TEST(McapWriter, LaysOutTheSpecificationsRecordsByteForByte) {
    VectorSink sink;
    WriterOptions o;
    o.compression = Compression::None;
    Writer w(sink, o);
    const auto schema = w.add_schema("tritonz::msg::Leak", "omgidl", "struct Leak {};");
    const auto channel = w.add_channel(schema, "sensing/leak", "cdr", {{"partition", "tritonz/rov"}});
    w.write(channel, 1000, 900, Bytes{0, 1, 0, 0, 0xAA});
    w.write(channel, 2000, 1900, Bytes{0, 1, 0, 0, 0xBB, 0xCC});
    w.close();
    const Bytes& b = sink.bytes();

    // Magic, then Header {profile "", library "tritonz"}.
    ASSERT_EQ(Bytes(b.begin(), b.begin() + 8), Bytes(std::begin(kMagic), std::end(kMagic)));
    std::size_t at = 8;
    EXPECT_EQ(b[at], 0x01);
    EXPECT_EQ(le(b, at + 1, 8), 4u + 0 + 4 + 7);
    at += 9;
    EXPECT_EQ(str_at(b, at), "");
    EXPECT_EQ(str_at(b, at), "tritonz");
    // Schema {id 1, name, encoding, data}.
    EXPECT_EQ(b[at], 0x03);
    const auto schema_len = le(b, at + 1, 8);
    std::size_t s = at + 9;
    EXPECT_EQ(le(b, s, 2), 1u);
    s += 2;
    EXPECT_EQ(str_at(b, s), "tritonz::msg::Leak");
    EXPECT_EQ(str_at(b, s), "omgidl");
    EXPECT_EQ(str_at(b, s), "struct Leak {};");
    EXPECT_EQ(s, at + 9 + schema_len);
    at = s;
    // Channel {id 0, schema 1, topic, encoding, metadata map}.
    EXPECT_EQ(b[at], 0x04);
    std::size_t c = at + 9;
    EXPECT_EQ(le(b, c, 2), 0u);
    EXPECT_EQ(le(b, c + 2, 2), 1u);
    c += 4;
    EXPECT_EQ(str_at(b, c), "sensing/leak");
    EXPECT_EQ(str_at(b, c), "cdr");
    EXPECT_EQ(le(b, c, 4), 4u + 9 + 4 + 11);  // the map's byte length
    c += 4;
    EXPECT_EQ(str_at(b, c), "partition");
    EXPECT_EQ(str_at(b, c), "tritonz/rov");
    at = c;
    // Chunk {start 1000, end 2000, uncompressed size, CRC, "", records}.
    const std::size_t chunk_at = at;
    EXPECT_EQ(b[at], 0x06);
    const auto chunk_len = le(b, at + 1, 8);
    std::size_t k = at + 9;
    EXPECT_EQ(le(b, k, 8), 1000u);
    EXPECT_EQ(le(b, k + 8, 8), 2000u);
    const auto records_size = le(b, k + 16, 8);
    const auto records_crc = le(b, k + 24, 4);
    k += 28;
    EXPECT_EQ(str_at(b, k), "");
    EXPECT_EQ(le(b, k, 8), records_size);
    k += 8;
    const std::size_t records_at = k;
    EXPECT_EQ(records_crc, zlib_crc(b, records_at, records_at + records_size));
    // The first message inside: {channel 0, sequence 1, log 1000, publish 900, data}.
    EXPECT_EQ(b[records_at], 0x05);
    EXPECT_EQ(le(b, records_at + 1, 8), 2u + 4 + 8 + 8 + 5);
    EXPECT_EQ(le(b, records_at + 9, 2), 0u);
    EXPECT_EQ(le(b, records_at + 11, 4), 1u);
    EXPECT_EQ(le(b, records_at + 15, 8), 1000u);
    EXPECT_EQ(le(b, records_at + 23, 8), 900u);
    EXPECT_EQ(b[records_at + 31 + 4], 0xAA);
    const std::size_t second_at = records_at + 9 + 27;
    EXPECT_EQ(le(b, second_at + 11, 4), 2u);
    at = chunk_at + 9 + chunk_len;
    EXPECT_EQ(at, records_at + records_size);
    // MessageIndex {channel 0, [(1000, 0), (2000, offset of the second)]}.
    EXPECT_EQ(b[at], 0x07);
    EXPECT_EQ(le(b, at + 9, 2), 0u);
    EXPECT_EQ(le(b, at + 11, 4), 32u);
    EXPECT_EQ(le(b, at + 15, 8), 1000u);
    EXPECT_EQ(le(b, at + 23, 8), 0u);
    EXPECT_EQ(le(b, at + 31, 8), 2000u);
    EXPECT_EQ(le(b, at + 39, 8), second_at - records_at);
    at += 9 + le(b, at + 1, 8);
    // DataEnd: the CRC of everything before it.
    EXPECT_EQ(b[at], 0x0F);
    EXPECT_EQ(le(b, at + 9, 4), zlib_crc(b, 0, at));
    const std::size_t summary_at = at + 9 + 4;
    // Footer and closing magic; the footer's CRC covers the summary up to its own CRC field.
    const std::size_t footer_at = b.size() - 8 - 29;
    EXPECT_EQ(b[footer_at], 0x02);
    EXPECT_EQ(le(b, footer_at + 1, 8), 20u);
    EXPECT_EQ(le(b, footer_at + 9, 8), summary_at);
    const auto offsets_at = le(b, footer_at + 17, 8);
    EXPECT_EQ(le(b, footer_at + 25, 4), zlib_crc(b, summary_at, footer_at + 25));
    EXPECT_EQ(Bytes(b.end() - 8, b.end()), Bytes(std::begin(kMagic), std::end(kMagic)));
    // Summary offsets: one per group (schema, channel, statistics, chunk index), each pointing at
    // a record of its opcode.
    std::vector<int> groups;
    for (std::size_t p = offsets_at; p < footer_at; p += 9 + 17) {
        ASSERT_EQ(b[p], 0x0E);
        const int op = b[p + 9];
        groups.push_back(op);
        EXPECT_EQ(b[le(b, p + 10, 8)], op);
    }
    EXPECT_EQ(groups, (std::vector<int>{0x03, 0x04, 0x0B, 0x08}));
    // The chunk index points at the chunk.
    Reader r = Reader::from_bytes(b);
    const auto& sum = r.summary();
    ASSERT_TRUE(sum.has_summary);
    ASSERT_EQ(sum.chunks.size(), 1u);
    EXPECT_EQ(sum.chunks[0].chunk_start_offset, chunk_at);
    EXPECT_EQ(sum.chunks[0].chunk_length, 9 + chunk_len);
    EXPECT_EQ(sum.statistics.message_count, 2u);
    EXPECT_EQ(sum.statistics.channel_message_counts.at(0), 2u);
    EXPECT_EQ(sum.statistics.message_start_time, 1000u);
    EXPECT_EQ(sum.statistics.message_end_time, 2000u);
}

// Many messages over several zstd chunks, read back by the summary and in order.
Bytes sample_file(int messages, std::size_t chunk_size = 4096) {
    VectorSink sink;
    WriterOptions o;
    o.chunk_size = chunk_size;
    Writer w(sink, o);
    const auto s = w.add_schema("tritonz::msg::Battery", "omgidl", "struct Battery {};");
    const auto a = w.add_channel(s, "sensing/battery", "cdr", {});
    const auto b = w.add_channel(s, "sensing/battery2", "cdr", {});
    for (int i = 0; i < messages; ++i) {
        Bytes data(100, static_cast<std::uint8_t>(i));
        w.write(i % 3 == 0 ? b : a, 1'000'000ULL * static_cast<std::uint64_t>(i), 7, data);
    }
    w.close();
    return sink.bytes();
}

TEST(McapReader, ReadsEveryMessageBackInOrderFromZstdChunks) {
    const auto bytes = sample_file(500);
    Reader r = Reader::from_bytes(bytes);
    const auto& s = r.summary();
    ASSERT_TRUE(s.has_summary);
    EXPECT_GT(s.chunks.size(), 5u);
    EXPECT_EQ(s.chunks[0].compression, "zstd");
    EXPECT_LT(s.chunks[0].compressed_size, s.chunks[0].uncompressed_size);
    EXPECT_EQ(s.statistics.message_count, 500u);
    EXPECT_EQ(s.statistics.channel_message_counts.at(1), 167u);
    int n = 0;
    std::uint32_t last_seq_a = 0;
    r.for_each_message([&](const Channel& c, const Message& m) {
        EXPECT_EQ(m.log_time, 1'000'000ULL * static_cast<std::uint64_t>(n));
        EXPECT_EQ(m.data.size(), 100u);
        EXPECT_EQ(m.data[0], static_cast<std::uint8_t>(n));
        if (c.topic == "sensing/battery") {
            EXPECT_EQ(m.sequence, last_seq_a + 1);
            last_seq_a = m.sequence;
        }
        ++n;
        return true;
    });
    EXPECT_EQ(n, 500);
}

TEST(McapWriter, ClosesAChunkAfterItsLogTimeSpanSoACutLosesAtMostThat) {
    VectorSink sink;
    WriterOptions o;
    o.chunk_span_ns = 1'000'000'000;
    Writer w(sink, o);
    const auto ch = w.add_channel(0, "t", "cdr", {});
    for (int i = 0; i < 30; ++i) {
        w.write(ch, 200'000'000ULL * static_cast<std::uint64_t>(i), 0, Bytes{0, 1, 0, 0});  // 5 Hz for 6 s
    }
    w.close();
    Reader r = Reader::from_bytes(sink.bytes());
    EXPECT_EQ(r.summary().chunks.size(), 6u);
}

// A disk that fills: what a write cannot hold, it refuses whole.
class FullDisk final : public ByteSink {
public:
    explicit FullDisk(std::size_t capacity) : capacity_(capacity) {}
    void write(std::span<const std::uint8_t> b) override {
        const auto room = capacity_ - bytes.size();
        bytes.insert(bytes.end(), b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min(room, b.size())));
        if (b.size() > room) {
            throw McapError("cannot write: No space left on device");
        }
    }
    bool truncate(std::uint64_t size) override {
        bytes.resize(std::min<std::uint64_t>(size, bytes.size()));
        return true;
    }
    Bytes bytes;

private:
    std::size_t capacity_;
};

TEST(McapWriter, AFullDiskLosesTheChunkThatDidNotFitAndTheFileStillClosesWithItsSummary) {
    FullDisk disk(60'000);
    WriterOptions o;
    o.chunk_size = 8'000;
    o.compression = Compression::None;
    Writer w(disk, o);
    const auto ch = w.add_channel(0, "video/frame", "cdr", {});
    std::uint64_t written = 0;
    EXPECT_THROW(
        for (int i = 0; i < 1000; ++i) {
            w.write(ch, static_cast<std::uint64_t>(i), 0, Bytes(1000, 1));
            ++written;
        },
        McapError);
    EXPECT_LT(disk.bytes.size(), 60'000u);  // the half-written chunk is gone again
    w.close();
    Reader r = Reader::from_bytes(disk.bytes);
    const auto& s = r.summary();
    ASSERT_TRUE(s.has_summary) << s.cut_reason;
    EXPECT_GT(s.statistics.message_count, 40u);
    EXPECT_LT(s.statistics.message_count, written);
    std::uint64_t read = 0;
    r.for_each_message([&](const Channel&, const Message& m) {
        EXPECT_EQ(m.log_time, read++);
        return true;
    });
    EXPECT_EQ(read, s.statistics.message_count);
}

TEST(McapWriter, NoRoomEvenForTheSummaryLeavesAFileThatReadsBackToItsLastChunk) {
    // Three chunks of four 1480-byte messages (6172 bytes each) after 61 bytes of magic, header
    // and channel, and 100 bytes to spare: the fourth chunk does not fit, nor does the summary.
    FullDisk disk(61 + 3 * 6172 + 100);
    WriterOptions o;
    o.chunk_size = 6'000;
    o.compression = Compression::None;
    Writer w(disk, o);
    const auto ch = w.add_channel(0, "t", "cdr", {});
    EXPECT_THROW(
        for (int i = 0; i < 100; ++i) { w.write(ch, static_cast<std::uint64_t>(i), 0, Bytes(1480, 2)); }, McapError);
    EXPECT_THROW(w.close(), McapError);
    EXPECT_EQ(disk.bytes.size(), 61u + 3 * 6172);  // ends where the third chunk ended
    Reader r = Reader::from_bytes(disk.bytes);
    const auto& s = r.summary();
    EXPECT_FALSE(s.has_summary);
    EXPECT_NE(s.cut_reason.find("without its data end and footer"), std::string::npos) << s.cut_reason;
    EXPECT_EQ(s.statistics.message_count, 12u);
}

TEST(McapReader, ACutFileReadsBackUpToItsLastCompleteChunkAndRepairs) {
    Fixture f;
    const auto whole = sample_file(500);
    Reader full = Reader::from_bytes(whole);
    const auto chunks = full.summary().chunks;
    // Cut in the middle of the fourth chunk: three chunks' messages read back.
    const auto cut_at = chunks[3].chunk_start_offset + chunks[3].chunk_length / 2;
    std::uint64_t in_three = 0;
    Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut_at));
    {
        Reader first3 = Reader::from_bytes(whole);
        int chunk = 0;
        first3.for_each_message([&](const Channel&, const Message& m) {
            while (chunk < 3 && m.log_time > chunks[static_cast<std::size_t>(chunk)].message_end_time) {
                ++chunk;
            }
            if (chunk < 3) {
                ++in_three;
            }
            return chunk < 3;
        });
    }
    write_file(f.dir / "cut.mcap", cut);
    Reader r = Reader::open_file((f.dir / "cut.mcap").string());
    const auto& s = r.summary();
    EXPECT_FALSE(s.has_summary);
    EXPECT_NE(s.cut_reason.find("runs past the end of the file"), std::string::npos) << s.cut_reason;
    EXPECT_EQ(s.chunks.size(), 3u);
    EXPECT_EQ(s.statistics.message_count, in_three);
    std::uint64_t seen = 0;
    r.for_each_message([&](const Channel&, const Message&) { return ++seen, true; });
    EXPECT_EQ(seen, in_three);

    EXPECT_EQ(repair((f.dir / "cut.mcap").string(), (f.dir / "fixed.mcap").string()), in_three);
    Reader fixed = Reader::open_file((f.dir / "fixed.mcap").string());
    EXPECT_TRUE(fixed.summary().has_summary);
    EXPECT_EQ(fixed.summary().statistics.message_count, in_three);
    EXPECT_EQ(fixed.summary().channels.size(), 2u);
    // A file is never overwritten.
    EXPECT_THROW(repair((f.dir / "cut.mcap").string(), (f.dir / "fixed.mcap").string()), McapError);
}

TEST(McapReader, NamesWhatIsWrongAndWhere) {
    auto expect_error = [](const Bytes& b, const std::string& words) {
        try {
            Reader r = Reader::from_bytes(b);
            r.summary();
            r.for_each_message([](const Channel&, const Message&) { return true; });
            ADD_FAILURE() << "no error, expected: " << words;
        } catch (const McapError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    expect_error({}, "not an MCAP file: 0 bytes");
    expect_error(Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'}, "not an MCAP file: the first 8 bytes");
    // A flipped byte inside a chunk's compressed records: zstd or the CRC says so, with the offset.
    auto damaged = sample_file(200);
    Reader good = Reader::from_bytes(damaged);
    const auto chunk = good.summary().chunks[1];
    damaged[chunk.chunk_start_offset + chunk.chunk_length - 10] ^= 0x5A;
    expect_error(damaged, "chunk at byte " + std::to_string(chunk.chunk_start_offset));
}

TEST(McapReader, ADamagedSummaryIsCaughtByItsCrcAndTheFileReadByAScan) {
    auto bytes = sample_file(50);
    bytes[bytes.size() - 8 - 29 - 20] ^= 0x01;  // inside the summary offsets
    Reader r = Reader::from_bytes(bytes);
    const auto& s = r.summary();
    EXPECT_FALSE(s.has_summary);
    EXPECT_NE(s.cut_reason.find("does not match the footer's CRC"), std::string::npos) << s.cut_reason;
    EXPECT_EQ(s.statistics.message_count, 50u);
    std::uint64_t n = 0;
    r.for_each_message([&](const Channel&, const Message&) { return ++n, true; });
    EXPECT_EQ(n, 50u);
}

TEST(FileSink, CutsBackOnlyWhatReachedTheFile) {
    Fixture f;
    const auto path = (f.dir / "s.mcap").string();
    FileSink sink(path);
    sink.write(Bytes(100, 1));
    sink.flush();
    sink.write(Bytes(50, 2));  // still in the buffer
    EXPECT_FALSE(sink.truncate(120));  // past what the file holds: it would grow with zeros
    EXPECT_TRUE(sink.truncate(60));
    sink.write(Bytes(10, 3));
    sink.close();
    const auto b = read_file(path);
    ASSERT_EQ(b.size(), 70u);
    EXPECT_EQ(b[59], 1);
    EXPECT_EQ(b[60], 3);
}

TEST(McapReader, ScansACutFileWhoseLastRecordHeadIsCutShort) {
    const auto whole = sample_file(100);
    for (std::size_t cut = 9; cut < whole.size(); cut += whole.size() / 37) {
        Bytes b(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut));
        Reader r = Reader::from_bytes(b);
        const auto& s = r.summary();
        EXPECT_FALSE(s.has_summary) << cut;
        EXPECT_FALSE(s.cut_reason.empty()) << cut;
        EXPECT_LE(s.statistics.message_count, 100u);
    }
}

// The fuzzer's seeds (tests/fuzz/run.sh, mcap_reader_fuzz): with TRITONZ_FUZZ_SEEDS_OUT=DIR, a
// whole file, the same uncompressed, and cut ones, so mutations start from every record type.
TEST(McapSeeds, AreWrittenWhenAsked) {
    const char* dir = std::getenv("TRITONZ_FUZZ_SEEDS_OUT");
    if (dir == nullptr) {
        GTEST_SKIP() << "TRITONZ_FUZZ_SEEDS_OUT not set";
    }
    VectorSink plain;
    {
        WriterOptions o;
        o.compression = Compression::None;
        o.chunk_size = 300;
        Writer w(plain, o);
        const auto sc = w.add_schema("tritonz::msg::Leak", "omgidl", "struct Leak { boolean wet; };");
        const auto a = w.add_channel(sc, "sensing/leak", "cdr", {{"partition", "tritonz/v"}});
        const auto b = w.add_channel(0, "other", "json", {});
        for (int i = 0; i < 12; ++i) {
            w.write(i % 2 ? a : b, static_cast<std::uint64_t>(i) * 100, 1, Bytes{0, 1, 0, 0, static_cast<std::uint8_t>(i)});
        }
        w.close();
    }
    const auto zstd = sample_file(20, 600);
    const std::vector<std::pair<std::string, Bytes>> seeds{
        {"plain", plain.bytes()},
        {"zstd", zstd},
        {"plain-cut", Bytes(plain.bytes().begin(), plain.bytes().begin() + static_cast<std::ptrdiff_t>(plain.bytes().size() / 2))},
        {"zstd-cut", Bytes(zstd.begin(), zstd.begin() + static_cast<std::ptrdiff_t>(zstd.size() * 2 / 3))},
    };
    for (const auto& [name, bytes] : seeds) {
        write_file(fs::path(dir) / ("seed-" + name), bytes);
    }
}

// Every topic type's schema: its IDL with what it uses inlined and no preprocessor lines.
TEST(IdlSchemas, EveryTopicTypeHasItsIdlWithEveryTypeItUsesDefined) {
    // A member's type: "    Header hdr;" or "    sequence<Detection, 16> detections;" (enum values
    // are SHOUTED and end in a comma).
    const std::regex member(R"(^\s+(?:sequence<([A-Z][A-Za-z0-9_]*)|([A-Z][A-Za-z0-9_]*)\s+[a-z_][A-Za-z0-9_]*\s*;))");
    for (const auto& t : all_topics()) {
        const std::string type = t->type_name();
        const auto* idl = idl_schema(type);
        ASSERT_NE(idl, nullptr) << type;
        const auto name = type.substr(type.rfind(':') + 1);
        EXPECT_NE(idl->find("struct " + name + " {"), std::string::npos) << type;
        EXPECT_EQ(idl->find("#"), std::string::npos) << type << ": a preprocessor line is left";
        std::istringstream lines(*idl);
        for (std::string line; std::getline(lines, line);) {
            std::smatch m;
            if (std::regex_search(line, m, member)) {
                const auto used = m[1].matched ? m[1].str() : m[2].str();
                EXPECT_TRUE(idl->find("struct " + used + " {") != std::string::npos ||
                            idl->find("enum " + used + " {") != std::string::npos)
                    << type << " uses " << used << ", which its schema does not define";
            }
        }
    }
    EXPECT_EQ(idl_schema("tritonz::msg::NoSuchType"), nullptr);
}

// Each type of the contract through DiveRecorder and back: the same bytes, the same sample.
template <class Spec>
void round_trip(const Spec& spec, DiveRecorder& rec, std::vector<std::pair<std::string, Bytes>>& sent) {
    typename Spec::Type sample;
    sample.hdr().stamp_ns(1'700'000'000'123'456'789ULL);
    sample.hdr().seq(42);
    typename Spec::Support support;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
    ASSERT_TRUE(support.serialize(&sample, &payload));
    Bytes bytes(payload.data, payload.data + payload.length);
    ChannelInfo info{std::string(spec.name), support.getName(), "tritonz/rt", "x", "tritonz-test", false};
    rec.record(info, bytes, 5, 4);
    sent.emplace_back(std::string(spec.name), bytes);
}

TEST(DiveRecorder, RoundTripsEveryTypeOfTheContract) {
    Fixture f;
    const auto path = (f.dir / "all.mcap").string();
    std::vector<std::pair<std::string, Bytes>> sent;
    {
        DiveOptions o;
        o.file_name = [&](int) { return path; };
        DiveRecorder rec(o);
#define TRITONZ_ROUND_TRIP(id, ...) round_trip(topics::id, rec, sent);
        TRITONZ_TOPIC_LIST(TRITONZ_ROUND_TRIP)
#undef TRITONZ_ROUND_TRIP
        rec.close();
    }
    Reader r = Reader::open_file(path);
    const auto& s = r.summary();
    EXPECT_EQ(s.channels.size(), all_topics().size());
    std::size_t i = 0;
    r.for_each_message([&](const Channel& c, const Message& m) {
        EXPECT_EQ(c.topic, sent.at(i).first);
        EXPECT_EQ(m.data, sent.at(i).second) << c.topic;
        EXPECT_EQ(c.message_encoding, "cdr");
        EXPECT_EQ(c.metadata.at("partition"), "tritonz/rt");
        EXPECT_EQ(c.metadata.at("writer"), "tritonz-test");
        const auto& schema = s.schemas.at(c.schema_id);
        EXPECT_EQ(schema.encoding, "omgidl");
        const AnyTopic* t = find_topic(c.topic);
        EXPECT_EQ(schema.name, t->type_name());
        EXPECT_NE(t->decode_json(m.data).find("\"stamp_ns\":1700000000123456789"), std::string::npos) << c.topic;
        ++i;
        return true;
    });
    EXPECT_EQ(i, all_topics().size());
    // One schema per type, shared by the channels of that type.
    std::set<std::string> names;
    for (const auto& [id, sc] : s.schemas) {
        EXPECT_TRUE(names.insert(sc.name).second) << sc.name << " twice";
    }
}

TEST(DiveRecorder, SplitsBySizeAndOpensEachFileWithTheLatestState) {
    Fixture f;
    DiveOptions o;
    o.file_name = [&](int n) { return (f.dir / ("d_" + std::to_string(n) + ".mcap")).string(); };
    o.split_bytes = 20'000;
    o.mcap.chunk_size = 4096;
    ChannelInfo state{"propulsion/status", "tritonz::msg::PropulsionStatus", "tritonz/v", "state", "", true};
    ChannelInfo telemetry{"sensing/battery", "tritonz::msg::Battery", "tritonz/v", "telemetry", "", false};
    {
        DiveRecorder rec(o);
        rec.record(state, Bytes{0, 1, 0, 0, 1}, 1, 1);
        std::mt19937 noise(1);  // bytes zstd cannot shrink, so the file grows as they come
        for (int i = 0; i < 100; ++i) {
            Bytes data(500);
            for (auto& b : data) {
                b = static_cast<std::uint8_t>(noise());
            }
            rec.record(telemetry, data, 10 + static_cast<std::uint64_t>(i), 0);
        }
        rec.close();
        ASSERT_GE(rec.files().size(), 2u);
        EXPECT_EQ(rec.messages(), 101u + rec.files().size() - 1);
    }
    // The second file starts with the state sample it would otherwise lack.
    Reader second = Reader::open_file((f.dir / "d_1.mcap").string());
    bool first = true;
    second.for_each_message([&](const Channel& c, const Message& m) {
        if (first) {
            EXPECT_EQ(c.topic, "propulsion/status");
            EXPECT_EQ(m.data, (Bytes{0, 1, 0, 0, 1}));
            EXPECT_GE(m.log_time, 10u);  // logged as the file opened, not minutes before its first sample
            EXPECT_EQ(m.publish_time, 1u);  // and published when it was
        }
        first = false;
        return true;
    });
    EXPECT_FALSE(first);
}

TEST(DiveRecorder, SplitsByLogTime) {
    Fixture f;
    DiveOptions o;
    o.file_name = [&](int n) { return (f.dir / ("t_" + std::to_string(n) + ".mcap")).string(); };
    o.split_span_ns = 10'000'000'000ULL;
    ChannelInfo telemetry{"sensing/battery", "tritonz::msg::Battery", "tritonz/v", "telemetry", "", false};
    DiveRecorder rec(o);
    for (int i = 0; i <= 30; ++i) {
        rec.record(telemetry, Bytes{0, 1, 0, 0}, 1'000'000'000ULL * static_cast<std::uint64_t>(i), 0);  // 1 Hz for 30 s
    }
    rec.close();
    ASSERT_EQ(rec.files().size(), 4u);
    EXPECT_EQ(rec.files()[0].messages, 10u);
    EXPECT_EQ(rec.files()[3].messages, 1u);
}

TEST(DiveDirectory, KeepsTheFloorByRemovingTheOldestDivesButNeverTheCurrent) {
    Fixture f;
    for (const auto* name : {"dive-20261201-100000.mcap", "dive-20261202-100000.mcap", "dive-20261203-100000.mcap", "notes.txt"}) {
        write_file(f.dir / name, Bytes(10, 0));
    }
    std::uint64_t free = 100;
    DiveDirectory d(f.dir.string(), 300, FloorPolicy::DeleteOldest, [&](const std::string&) {
        return free + 100 * (3 - std::min<std::uint64_t>(3, d.dives().size()));  // each removal frees 100
    });
    const auto current = (f.dir / "dive-20261203-100000.mcap").string();
    auto decision = d.keep_floor(current);
    EXPECT_TRUE(decision.may_record);
    ASSERT_EQ(decision.deleted.size(), 2u);
    EXPECT_EQ(fs::path(decision.deleted[0]).filename(), "dive-20261201-100000.mcap");
    EXPECT_EQ(fs::path(decision.deleted[1]).filename(), "dive-20261202-100000.mcap");
    EXPECT_TRUE(fs::exists(current));
    EXPECT_TRUE(fs::exists(f.dir / "notes.txt"));
    // Nothing older left and still under the floor: recording stops, and says why.
    free = 50;
    decision = d.keep_floor(current);
    EXPECT_FALSE(decision.may_record);
    EXPECT_NE(decision.reason.find("below the floor"), std::string::npos) << decision.reason;
    EXPECT_TRUE(fs::exists(current));
}

TEST(DiveDirectory, StopPolicyRemovesNothing) {
    Fixture f;
    write_file(f.dir / "dive-20261201-100000.mcap", Bytes(10, 0));
    DiveDirectory d(f.dir.string(), 300, FloorPolicy::Stop, [](const std::string&) { return 10; });
    const auto decision = d.keep_floor("");
    EXPECT_FALSE(decision.may_record);
    EXPECT_TRUE(decision.deleted.empty());
    EXPECT_TRUE(fs::exists(f.dir / "dive-20261201-100000.mcap"));
}

TEST(DiveDirectory, NamesFilesByUtcStampWithoutClobbering) {
    Fixture f;
    DiveDirectory d(f.dir.string(), 0, FloorPolicy::Stop);
    const std::int64_t t = 1'766'390'400'000'000'000;  // 2025-12-22 08:00:00 UTC
    const auto first = d.next_file(t);
    EXPECT_EQ(fs::path(first).filename(), "dive-20251222-080000.mcap");
    write_file(first, Bytes{});
    EXPECT_EQ(fs::path(d.next_file(t)).filename(), "dive-20251222-080000-1.mcap");
    write_file(d.next_file(t), Bytes{});
    for (int i = 0; i < 9; ++i) {
        write_file(d.next_file(t), Bytes{});
    }
    write_file(d.next_file(t - 1'000'000'000), Bytes{});
    // Oldest first: by stamp, then by count (as text "-1" and "-10" would come before ".mcap").
    std::vector<std::string> names;
    for (const auto& p : d.dives()) {
        names.push_back(fs::path(p).filename().string());
    }
    ASSERT_EQ(names.size(), 12u);
    EXPECT_EQ(names[0], "dive-20251222-075959.mcap");
    EXPECT_EQ(names[1], "dive-20251222-080000.mcap");
    EXPECT_EQ(names[2], "dive-20251222-080000-1.mcap");
    EXPECT_EQ(names[11], "dive-20251222-080000-10.mcap");
}

// The serialized type keeps the real type's key: one instance per health service, as the real
// type gives.
TEST(SerializedType, KeepsTheRealTypesNameAndKey) {
    msg::Health h;
    h.service("propulsion");
    msg::HealthPubSubType real;
    SerializedPubSubType<msg::HealthPubSubType> raw;
    EXPECT_EQ(std::string(raw.getName()), std::string(real.getName()));
    EXPECT_TRUE(raw.m_isGetKeyDefined);
    EXPECT_EQ(raw.m_typeSize, real.m_typeSize);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(real.getSerializedSizeProvider(&h)());
    ASSERT_TRUE(real.serialize(&h, &payload));
    SerializedSample sample;
    ASSERT_TRUE(raw.deserialize(&payload, &sample));
    EXPECT_EQ(sample.bytes.size(), payload.length);
    eprosima::fastrtps::rtps::InstanceHandle_t from_real, from_raw;
    ASSERT_TRUE(real.getKey(&h, &from_real));
    ASSERT_TRUE(raw.getKey(&sample, &from_raw));
    EXPECT_EQ(from_real, from_raw);
    // And writes the bytes back as they were.
    eprosima::fastrtps::rtps::SerializedPayload_t out(static_cast<std::uint32_t>(sample.bytes.size()));
    ASSERT_TRUE(raw.serialize(&sample, &out));
    EXPECT_EQ(Bytes(out.data, out.data + out.length), sample.bytes);
}

TEST(SerializedType, RestampSetsTheHeaderAndKeepsTheRest) {
    const AnyTopic* t = find_topic("system/health");
    msg::Health h;
    h.service("sensing");
    h.hdr().stamp_ns(5);
    h.detail("ok");
    msg::HealthPubSubType real;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(real.getSerializedSizeProvider(&h)());
    ASSERT_TRUE(real.serialize(&h, &payload));
    Bytes bytes(payload.data, payload.data + payload.length);
    ASSERT_TRUE(t->restamp(bytes, 1234567));
    const auto json = t->decode_json(bytes);
    EXPECT_NE(json.find("\"stamp_ns\":1234567"), std::string::npos) << json;
    EXPECT_NE(json.find("\"service\":\"sensing\""), std::string::npos) << json;
    Bytes junk{0, 1, 0, 0, 9};
    EXPECT_FALSE(t->restamp(junk, 1));
    EXPECT_THROW(t->decode_json(junk), ValueError);
}

}  // namespace
}  // namespace tritonz::recording
