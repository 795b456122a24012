#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "mcap_bytes.hpp"
#include "tritonz/recording/mcap.hpp"

namespace tritonz::recording {

using detail::In;

struct Reader::Source {
    virtual ~Source() = default;
    virtual std::uint64_t size() const = 0;
    // Up to n bytes from offset (fewer at the end of the file).
    virtual std::vector<std::uint8_t> read(std::uint64_t offset, std::uint64_t n) const = 0;
};

namespace {

constexpr std::uint64_t kFooterRecord = 1 + 8 + 20;  // opcode, length, two offsets and a CRC
constexpr std::uint64_t kRecordHead = 1 + 8;

struct MemorySource final : Reader::Source {
    std::vector<std::uint8_t> bytes;
    std::uint64_t size() const override { return bytes.size(); }
    std::vector<std::uint8_t> read(std::uint64_t offset, std::uint64_t n) const override {
        if (offset >= bytes.size()) {
            return {};
        }
        const auto end = offset + std::min<std::uint64_t>(n, bytes.size() - offset);
        return {bytes.begin() + static_cast<std::ptrdiff_t>(offset), bytes.begin() + static_cast<std::ptrdiff_t>(end)};
    }
};

struct FileSource final : Reader::Source {
    int fd = -1;
    std::uint64_t bytes = 0;
    std::string path;
    ~FileSource() override {
        if (fd >= 0) {
            ::close(fd);
        }
    }
    std::uint64_t size() const override { return bytes; }
    std::vector<std::uint8_t> read(std::uint64_t offset, std::uint64_t n) const override {
        if (offset >= bytes) {
            return {};
        }
        n = std::min(n, bytes - offset);
        std::vector<std::uint8_t> out(n);
        std::uint64_t done = 0;
        while (done < n) {
            const auto got = ::pread(fd, out.data() + done, n - done, static_cast<off_t>(offset + done));
            if (got < 0 && errno == EINTR) {
                continue;
            }
            if (got <= 0) {
                throw McapError("cannot read " + path + " at byte " + std::to_string(offset + done) + ": " +
                                (got < 0 ? std::strerror(errno) : "end of file"));
            }
            done += static_cast<std::uint64_t>(got);
        }
        return out;
    }
};

Schema parse_schema(In& in) {
    Schema s;
    s.id = in.u16();
    s.name = in.str();
    s.encoding = in.str();
    s.data = in.str();
    return s;
}

Channel parse_channel(In& in) {
    Channel c;
    c.id = in.u16();
    c.schema_id = in.u16();
    c.topic = in.str();
    c.message_encoding = in.str();
    c.metadata = in.string_map();
    return c;
}

Message parse_message(In& in) {
    Message m;
    m.channel_id = in.u16();
    m.sequence = in.u32();
    m.log_time = in.u64();
    m.publish_time = in.u64();
    const auto d = in.rest();
    m.data.assign(d.begin(), d.end());
    return m;
}

std::string at(std::uint64_t offset) { return " at byte " + std::to_string(offset); }

std::string record_name(Opcode op) {
    static const char* const names[] = {"",          "header", "footer",          "schema",     "channel",  "message",
                                        "chunk",     "message index", "chunk index", "attachment", "attachment index",
                                        "statistics", "metadata",     "metadata index", "summary offset", "data end"};
    const auto i = static_cast<std::size_t>(op);
    return i > 0 && i < std::size(names) ? names[i] : "record of opcode " + std::to_string(i);
}

// A chunk's records, decompressed and checked against its CRC.
std::vector<std::uint8_t> chunk_records(In& in, std::uint64_t offset, ChunkIndex* index) {
    ChunkIndex ci;
    ci.message_start_time = in.u64();
    ci.message_end_time = in.u64();
    ci.uncompressed_size = in.u64();
    const auto crc = in.u32();
    ci.compression = in.str();
    const auto packed = in.take(in.u64());
    ci.compressed_size = packed.size();
    ci.chunk_start_offset = offset;
    // Ours are about 1 MB; a chunk of 256 MB would be a video-only writer's at most. Larger is a
    // damaged or hostile file, not memory to hand out.
    if (ci.uncompressed_size > (std::uint64_t{256} << 20)) {
        throw McapError("chunk" + at(offset) + " claims " + std::to_string(ci.uncompressed_size) +
                        " bytes uncompressed, over the 256 MB this reader takes");
    }
    std::vector<std::uint8_t> out;
    if (ci.compression.empty()) {
        out.assign(packed.begin(), packed.end());
    } else if (ci.compression == "zstd") {
        const auto declared = ZSTD_getFrameContentSize(packed.data(), packed.size());
        if (declared == ZSTD_CONTENTSIZE_ERROR || (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != ci.uncompressed_size)) {
            throw McapError("chunk" + at(offset) + ": its zstd frame does not hold the " + std::to_string(ci.uncompressed_size) +
                            " bytes the chunk says");
        }
        out.resize(ci.uncompressed_size);
        const auto n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
        if (ZSTD_isError(n) || n != out.size()) {
            throw McapError("chunk" + at(offset) + ": zstd data does not decompress to its " +
                            std::to_string(ci.uncompressed_size) + " bytes" +
                            (ZSTD_isError(n) ? std::string(" (") + ZSTD_getErrorName(n) + ")" : std::string()));
        }
    } else {
        throw McapError("chunk" + at(offset) + " uses compression '" + ci.compression + "', which this reader does not take");
    }
    if (out.size() != ci.uncompressed_size) {
        throw McapError("chunk" + at(offset) + " holds " + std::to_string(out.size()) + " bytes, not its " +
                        std::to_string(ci.uncompressed_size));
    }
    if (crc != 0 && crc32(out) != crc) {
        throw McapError("chunk" + at(offset) + ": its CRC does not match its records");
    }
    if (index) {
        *index = std::move(ci);
    }
    return out;
}

using Visit = std::function<bool(const Channel&, const Message&)>;

// The records inside a chunk (schemas, channels, messages). False when the visitor stopped.
bool walk_chunk(const std::vector<std::uint8_t>& records, std::uint64_t chunk_offset, Summary& s, const Visit* visit) {
    std::uint64_t pos = 0;
    while (pos < records.size()) {
        const std::string where = "record " + std::to_string(pos) + " bytes into the chunk" + at(chunk_offset);
        if (records.size() - pos < kRecordHead) {
            throw McapError(where + " is cut short");
        }
        In head(std::span<const std::uint8_t>(records).subspan(pos, kRecordHead), where, chunk_offset);
        const auto op = static_cast<Opcode>(head.u8());
        const auto len = head.u64();
        if (len > records.size() - pos - kRecordHead) {
            throw McapError(where + " is longer than the chunk");
        }
        In in(std::span<const std::uint8_t>(records).subspan(pos + kRecordHead, len), where, chunk_offset);
        if (op == Opcode::Schema) {
            auto sc = parse_schema(in);
            if (sc.id != 0) {  // the specification: a schema of id 0 is invalid, readers ignore it
                s.schemas[sc.id] = std::move(sc);
            }
        } else if (op == Opcode::Channel) {
            auto c = parse_channel(in);
            s.channels[c.id] = std::move(c);
        } else if (op == Opcode::Message) {
            const auto m = parse_message(in);
            const auto ch = s.channels.find(m.channel_id);
            if (ch == s.channels.end()) {
                throw McapError(where + ": a message on channel " + std::to_string(m.channel_id) + ", which is not defined");
            }
            if (visit && !(*visit)(ch->second, m)) {
                return false;
            }
        }
        pos += kRecordHead + len;
    }
    return true;
}

}  // namespace

Reader::Reader(std::unique_ptr<Source> source) : source_(std::move(source)) {}
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

Reader Reader::open_file(const std::string& path) {
    auto src = std::make_unique<FileSource>();
    src->path = path;
    src->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (src->fd < 0) {
        throw McapError("cannot open " + path + ": " + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(src->fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        throw McapError(path + " is not a regular file");
    }
    src->bytes = static_cast<std::uint64_t>(st.st_size);
    return Reader(std::move(src));
}

Reader Reader::from_bytes(std::vector<std::uint8_t> bytes) {
    auto src = std::make_unique<MemorySource>();
    src->bytes = std::move(bytes);
    return Reader(std::move(src));
}

namespace {

bool is_magic(const std::vector<std::uint8_t>& b) { return b.size() == 8 && std::equal(b.begin(), b.end(), kMagic); }

// The data section record by record: what a cut file still holds. Sets cut_reason where it stops
// early. With a visitor, messages are passed on (in file order) as the scan goes.
bool scan(const Reader::Source& src, Summary& s, const Visit* visit) {
    std::uint64_t pos = sizeof(kMagic);
    const auto size = src.size();
    s.statistics = {};
    s.chunks.clear();
    Statistics& st = s.statistics;
    const auto count_into = [](Statistics& into, const Message& m) {
        if (into.message_count == 0) {
            into.message_start_time = m.log_time;
            into.message_end_time = m.log_time;
        }
        ++into.message_count;
        ++into.channel_message_counts[m.channel_id];
        into.message_start_time = std::min(into.message_start_time, m.log_time);
        into.message_end_time = std::max(into.message_end_time, m.log_time);
    };
    bool ended = false;
    while (pos < size) {
        if (size - pos < kRecordHead) {
            s.cut_reason = "the record" + at(pos) + " is cut short (" + std::to_string(size - pos) + " bytes left)";
            break;
        }
        const auto head_bytes = src.read(pos, kRecordHead);
        In head(head_bytes, "record", pos);
        const auto op = static_cast<Opcode>(head.u8());
        const auto len = head.u64();
        if (len > size - pos - kRecordHead) {
            s.cut_reason = "the " + record_name(op) + at(pos) + " (" + std::to_string(len) + " bytes) runs past the end of the file";
            break;
        }
        if (op == Opcode::DataEnd || op == Opcode::Footer) {
            ended = true;
            s.readable_bytes = pos;
            // Scanned because the footer did not lead to a summary: the end is what was cut.
            s.cut_reason = "the data section is whole, but the summary after it" + at(pos) + " is cut (no footer)";
            break;
        }
        try {
            const auto content = src.read(pos + kRecordHead, len);
            In in(content, "record", pos);
            if (op == Opcode::Header) {
                s.profile = in.str();
                s.library = in.str();
            } else if (op == Opcode::Schema) {
                auto sc = parse_schema(in);
                if (sc.id != 0) {
                    s.schemas[sc.id] = std::move(sc);
                }
            } else if (op == Opcode::Channel) {
                auto c = parse_channel(in);
                s.channels[c.id] = std::move(c);
            } else if (op == Opcode::Message) {
                const auto m = parse_message(in);
                const auto ch = s.channels.find(m.channel_id);
                if (ch == s.channels.end()) {
                    throw McapError("a message" + at(pos) + " on channel " + std::to_string(m.channel_id) + ", which is not defined");
                }
                count_into(st, m);
                if (visit && !(*visit)(ch->second, m)) {
                    return false;
                }
            } else if (op == Opcode::Chunk) {
                ChunkIndex ci;
                const auto records = chunk_records(in, pos, &ci);
                ci.chunk_length = kRecordHead + len;
                // Count first: a chunk that does not parse is not counted.
                Summary probe = s;
                Statistics counted = st;
                const Visit counting = [&](const Channel&, const Message& m) { return count_into(counted, m), true; };
                walk_chunk(records, pos, probe, &counting);
                s.schemas = probe.schemas;
                s.channels = probe.channels;
                st = counted;
                s.chunks.push_back(ci);
                ++st.chunk_count;
                if (visit && !walk_chunk(records, pos, s, visit)) {
                    return false;
                }
            }
        } catch (const McapError& e) {
            s.cut_reason = e.what();
            break;
        }
        pos += kRecordHead + len;
        s.readable_bytes = pos;
    }
    if (!ended && s.cut_reason.empty()) {
        s.cut_reason = "the file ends" + at(size) + " without its data end and footer";
    }
    st.schema_count = static_cast<std::uint16_t>(s.schemas.size());
    st.channel_count = static_cast<std::uint32_t>(s.channels.size());
    return true;
}

// From the footer: the summary section, when there is one and its CRC holds.
bool read_summary(const Reader::Source& src, Summary& s) {
    const auto size = src.size();
    if (size < 2 * sizeof(kMagic) + kFooterRecord || !is_magic(src.read(size - 8, 8))) {
        return false;
    }
    const auto footer_at = size - 8 - kFooterRecord;
    const auto footer = src.read(footer_at, kFooterRecord);
    In f(footer, "footer", footer_at);
    if (f.u8() != static_cast<std::uint8_t>(Opcode::Footer) || f.u64() != 20) {
        return false;
    }
    const auto summary_start = f.u64();
    const auto summary_offset_start = f.u64();
    const auto crc = f.u32();
    if (summary_start == 0 || summary_start > footer_at || (summary_offset_start != 0 && summary_offset_start < summary_start) ||
        summary_offset_start > footer_at) {
        return false;
    }
    auto bytes = src.read(summary_start, footer_at - summary_start);
    if (crc != 0) {
        auto checked = crc32(bytes);
        checked = crc32(std::span<const std::uint8_t>(footer).first(1 + 8 + 16), checked);
        if (checked != crc) {
            throw McapError("the summary at byte " + std::to_string(summary_start) + " does not match the footer's CRC");
        }
    }
    std::uint64_t pos = 0;
    const auto end = (summary_offset_start != 0 ? summary_offset_start : footer_at) - summary_start;
    bool have_stats = false;
    while (pos < end) {
        if (end - pos < kRecordHead) {
            throw McapError("the summary record" + at(summary_start + pos) + " is cut short");
        }
        In head(std::span<const std::uint8_t>(bytes).subspan(pos, kRecordHead), "summary record", summary_start + pos);
        const auto op = static_cast<Opcode>(head.u8());
        const auto len = head.u64();
        if (len > end - pos - kRecordHead) {
            throw McapError("the summary record" + at(summary_start + pos) + " runs past the summary");
        }
        In in(std::span<const std::uint8_t>(bytes).subspan(pos + kRecordHead, len), "summary record", summary_start + pos);
        if (op == Opcode::Schema) {
            auto sc = parse_schema(in);
            if (sc.id != 0) {  // the specification: a schema of id 0 is invalid, readers ignore it
                s.schemas[sc.id] = std::move(sc);
            }
        } else if (op == Opcode::Channel) {
            auto c = parse_channel(in);
            s.channels[c.id] = std::move(c);
        } else if (op == Opcode::Statistics) {
            auto& st = s.statistics;
            st.message_count = in.u64();
            st.schema_count = in.u16();
            st.channel_count = in.u32();
            st.attachment_count = in.u32();
            st.metadata_count = in.u32();
            st.chunk_count = in.u32();
            st.message_start_time = in.u64();
            st.message_end_time = in.u64();
            st.channel_message_counts = in.count_map();
            have_stats = true;
        } else if (op == Opcode::ChunkIndex) {
            ChunkIndex ci;
            ci.message_start_time = in.u64();
            ci.message_end_time = in.u64();
            ci.chunk_start_offset = in.u64();
            ci.chunk_length = in.u64();
            ci.message_index_offsets = in.count_map();
            ci.message_index_length = in.u64();
            ci.compression = in.str();
            ci.compressed_size = in.u64();
            ci.uncompressed_size = in.u64();
            if (ci.chunk_start_offset >= summary_start || ci.chunk_length < kRecordHead ||
                ci.chunk_length > summary_start - ci.chunk_start_offset) {
                throw McapError("a chunk index" + at(summary_start + pos) + " points outside the data section");
            }
            s.chunks.push_back(std::move(ci));
        }
        pos += kRecordHead + len;
    }
    if (!have_stats) {
        return false;  // counts would need a scan anyway
    }
    std::sort(s.chunks.begin(), s.chunks.end(),
              [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
    s.readable_bytes = size;
    return true;
}

}  // namespace

const Summary& Reader::summary() {
    if (summary_) {
        return *summary_;
    }
    Summary s;
    s.file_bytes = source_->size();
    if (!is_magic(source_->read(0, 8))) {
        throw McapError(s.file_bytes < 8 ? "not an MCAP file: " + std::to_string(s.file_bytes) + " bytes, shorter than its magic"
                                         : "not an MCAP file: the first 8 bytes are not MCAP's magic");
    }
    // The header, for the profile and the writing library.
    const auto head = source_->read(8, kRecordHead);
    if (head.size() == kRecordHead && head[0] == static_cast<std::uint8_t>(Opcode::Header)) {
        In h(head, "header", 8);
        h.u8();
        const auto len = h.u64();
        if (len <= s.file_bytes - 8 - kRecordHead && len < (1U << 20)) {
            const auto content = source_->read(8 + kRecordHead, len);
            In in(content, "header", 8);
            try {
                s.profile = in.str();
                s.library = in.str();
            } catch (const McapError&) {
            }
        }
    }
    std::string summary_error;
    bool whole = false;
    try {
        whole = read_summary(*source_, s);
    } catch (const McapError& e) {
        summary_error = e.what();  // a damaged summary: the chunks may still be whole
    }
    if (whole) {
        s.has_summary = true;
    } else {
        const auto profile = s.profile;
        const auto library = s.library;
        s = Summary{};
        s.file_bytes = source_->size();
        scan(*source_, s, nullptr);
        s.profile = profile;
        s.library = library;
        if (!summary_error.empty()) {
            s.cut_reason = summary_error + (s.cut_reason.empty() ? "" : "; " + s.cut_reason);
        }
    }
    summary_ = std::move(s);
    return *summary_;
}

void Reader::for_each_message(const Visit& visit) {
    Summary& s = const_cast<Summary&>(summary());
    if (!s.has_summary || (s.chunks.empty() && s.statistics.message_count > 0)) {
        Summary fresh;
        fresh.file_bytes = source_->size();
        scan(*source_, fresh, &visit);  // messages outside chunks, or a cut file: in file order
        return;
    }
    Summary state = s;  // chunks may define channels of their own
    for (const auto& ci : s.chunks) {
        const auto bytes = source_->read(ci.chunk_start_offset, ci.chunk_length);
        if (bytes.size() != ci.chunk_length || bytes.empty() || bytes[0] != static_cast<std::uint8_t>(Opcode::Chunk)) {
            throw McapError("the chunk index names a chunk" + at(ci.chunk_start_offset) + " that is not there");
        }
        In head(std::span<const std::uint8_t>(bytes).first(kRecordHead), "chunk", ci.chunk_start_offset);
        head.u8();
        const auto len = head.u64();
        if (len != ci.chunk_length - kRecordHead) {
            throw McapError("the chunk" + at(ci.chunk_start_offset) + " is not as long as its index says");
        }
        In in(std::span<const std::uint8_t>(bytes).subspan(kRecordHead), "chunk", ci.chunk_start_offset);
        const auto records = chunk_records(in, ci.chunk_start_offset, nullptr);
        if (!walk_chunk(records, ci.chunk_start_offset, state, &visit)) {
            return;
        }
    }
}

std::uint64_t repair(const std::string& in, const std::string& out) {
    auto reader = Reader::open_file(in);
    const auto s = reader.summary();
    FileSink sink(out);
    recording::WriterOptions options;
    options.profile = s.profile;
    options.library = s.library.empty() ? "tritonz" : s.library;
    Writer writer(sink, options);
    std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
    for (const auto& [id, sc] : s.schemas) {
        schema_ids[id] = writer.add_schema(sc.name, sc.encoding, sc.data);
    }
    for (const auto& [id, c] : s.channels) {
        channel_ids[id] = writer.add_channel(c.schema_id == 0 ? 0 : schema_ids[c.schema_id], c.topic, c.message_encoding, c.metadata);
    }
    std::uint64_t kept = 0;
    reader.for_each_message([&](const Channel& c, const Message& m) {
        const auto it = channel_ids.find(c.id);
        if (it != channel_ids.end()) {
            writer.write(it->second, m.log_time, m.publish_time, m.data);
            ++kept;
        }
        return true;
    });
    writer.close();
    sink.close();
    return kept;
}

}  // namespace tritonz::recording
