#pragma once
// MCAP (https://mcap.dev/spec), the container rosbag2 and Foxglove use: a writer with zstd chunks,
// message indexes and a summary, so a reader seeks without scanning, and a reader that takes a
// whole file by its summary or, when the summary is missing (a file cut by a power loss), by
// scanning up to the last complete chunk. No DDS here: records hold bytes.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace tritonz::recording {

// A file that is not MCAP, or breaks the specification: what is wrong and at which byte.
class McapError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
    Header = 0x01,
    Footer = 0x02,
    Schema = 0x03,
    Channel = 0x04,
    Message = 0x05,
    Chunk = 0x06,
    MessageIndex = 0x07,
    ChunkIndex = 0x08,
    Attachment = 0x09,
    AttachmentIndex = 0x0A,
    Statistics = 0x0B,
    Metadata = 0x0C,
    MetadataIndex = 0x0D,
    SummaryOffset = 0x0E,
    DataEnd = 0x0F,
};

struct Schema {
    std::uint16_t id = 0;
    std::string name;
    std::string encoding;
    std::string data;
};

struct Channel {
    std::uint16_t id = 0;
    std::uint16_t schema_id = 0;
    std::string topic;
    std::string message_encoding;
    std::map<std::string, std::string> metadata;
};

struct Message {
    std::uint16_t channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time = 0;      // nanoseconds
    std::uint64_t publish_time = 0;  // nanoseconds
    std::vector<std::uint8_t> data;
};

struct ChunkIndex {
    std::uint64_t message_start_time = 0;
    std::uint64_t message_end_time = 0;
    std::uint64_t chunk_start_offset = 0;
    std::uint64_t chunk_length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0;
    std::string compression;
    std::uint64_t compressed_size = 0;
    std::uint64_t uncompressed_size = 0;
};

struct Statistics {
    std::uint64_t message_count = 0;
    std::uint16_t schema_count = 0;
    std::uint32_t channel_count = 0;
    std::uint32_t attachment_count = 0;
    std::uint32_t metadata_count = 0;
    std::uint32_t chunk_count = 0;
    std::uint64_t message_start_time = 0;
    std::uint64_t message_end_time = 0;
    std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// Where the writer's bytes go: a file, or memory in tests.
class ByteSink {
public:
    virtual ~ByteSink() = default;
    virtual void write(std::span<const std::uint8_t> bytes) = 0;  // throws McapError (a full disk)
    virtual void flush() {}
    // Drops everything from `size` on (what a failed write left half written); false if it cannot.
    virtual bool truncate(std::uint64_t size) = 0;
};

class VectorSink final : public ByteSink {
public:
    void write(std::span<const std::uint8_t> bytes) override { bytes_.insert(bytes_.end(), bytes.begin(), bytes.end()); }
    bool truncate(std::uint64_t size) override {
        bytes_.resize(std::min<std::uint64_t>(size, bytes_.size()));
        return true;
    }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

private:
    std::vector<std::uint8_t> bytes_;
};

// Appends to a new file; each flush reaches the kernel, so a complete chunk survives a crash of
// this process (and, after the kernel's writeback, a power loss).
class FileSink final : public ByteSink {
public:
    explicit FileSink(const std::string& path);  // throws McapError: exists, unwritable
    ~FileSink() override;
    FileSink(const FileSink&) = delete;
    FileSink& operator=(const FileSink&) = delete;
    void write(std::span<const std::uint8_t> bytes) override;
    void flush() override;
    bool truncate(std::uint64_t size) override;
    void close();  // throws McapError when the last bytes cannot be written

private:
    std::string path_;
    int fd_ = -1;
    std::uint64_t written_ = 0;  // bytes that reached the file
    std::vector<std::uint8_t> buffer_;
};

enum class Compression { None, Zstd };

struct WriterOptions {
    std::string profile;  // "" for our own message encoding ("cdr" with omgidl schemas)
    std::string library = "tritonz";
    Compression compression = Compression::Zstd;
    std::size_t chunk_size = 1024 * 1024;          // uncompressed bytes at which a chunk is closed
    std::uint64_t chunk_span_ns = 1'000'000'000;   // and the log-time span, so a cut loses at most this
};

class Writer {
public:
    Writer(ByteSink& sink, WriterOptions options = {});  // writes magic and Header
    ~Writer();
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    // Schemas and channels go into the data section at once, before any message that uses them.
    std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
    std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                              const std::map<std::string, std::string>& metadata);
    // The sequence number counts per channel from 1.
    void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
               std::span<const std::uint8_t> data);
    // Closes an open chunk (its bytes reach the sink).
    void flush();
    // The last chunk, DataEnd, the summary (schemas, channels, statistics, chunk indexes), the
    // summary offsets, the footer and the closing magic. Nothing may be written after it.
    void close();
    // Bytes in the sink so far plus the open chunk's, for splitting by size.
    std::uint64_t size() const;
    const Statistics& statistics() const { return stats_; }

private:
    void emit(std::span<const std::uint8_t> bytes);
    void close_chunk();
    // What reached the sink whole is committed; a write that fails (a full disk) is rolled back
    // to the last commit, so the file ends on a record boundary and its summary can still follow
    // in the room the half-written chunk took.
    void commit();
    void rollback();
    void write_summary();
    // A schema or channel record straight into the file, rolled back whole if it does not fit;
    // the caller commits what else it changed (the open chunk's messages stay uncommitted).
    void emit_outside_chunks(const std::vector<std::uint8_t>& rec);

    ByteSink& sink_;
    WriterOptions options_;
    bool closed_ = false;
    bool broken_ = false;  // a rollback could not cut the file back
    std::uint64_t offset_ = 0;
    std::uint32_t data_crc_ = 0;
    std::vector<Schema> schemas_;
    std::vector<Channel> channels_;
    std::map<std::uint16_t, std::uint32_t> sequences_;
    Statistics stats_;
    std::uint64_t committed_offset_ = 0;
    std::uint32_t committed_crc_ = 0;
    Statistics committed_stats_;
    std::size_t committed_schemas_ = 0, committed_channels_ = 0;
    std::vector<ChunkIndex> chunk_indexes_;
    // The open chunk: its records, uncompressed, and each channel's (log time, offset) entries.
    std::vector<std::uint8_t> chunk_;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_entries_;
    std::uint64_t chunk_start_time_ = 0;
    std::uint64_t chunk_end_time_ = 0;
};

// A whole file as a reader sees it.
struct Summary {
    std::string profile;
    std::string library;
    std::map<std::uint16_t, Schema> schemas;
    std::map<std::uint16_t, Channel> channels;
    Statistics statistics;
    std::vector<ChunkIndex> chunks;
    bool has_summary = false;  // false: no footer (cut): what follows came from a scan
    // Where a cut or damaged file stops being readable, and why ("" for a whole file).
    std::string cut_reason;
    std::uint64_t readable_bytes = 0;
    std::uint64_t file_bytes = 0;
};

// Reads from a file (pread: the summary is read without the rest) or from memory.
class Reader {
public:
    struct Source;  // a file or memory
    static Reader open_file(const std::string& path);  // throws McapError
    static Reader from_bytes(std::vector<std::uint8_t> bytes);
    ~Reader();
    Reader(Reader&&) noexcept;
    Reader& operator=(Reader&&) noexcept;

    // From the summary when the file has one and it checks out; else by a scan. Throws McapError
    // when the start is not MCAP at all.
    const Summary& summary();
    // Every message in file order (chunk by chunk), with its channel; return false to stop.
    // A chunk whose CRC or compression is broken throws McapError naming its offset.
    void for_each_message(const std::function<bool(const Channel&, const Message&)>& visit);

private:
    explicit Reader(std::unique_ptr<Source> source);
    std::unique_ptr<Source> source_;
    std::optional<Summary> summary_;
};

// Rewrites a cut file with a proper summary into `out`: what the scan could read, every complete
// chunk's messages. Returns the number of messages kept.
std::uint64_t repair(const std::string& in, const std::string& out);

// CRC-32 as MCAP uses it (zlib's, ISO-HDLC).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace tritonz::recording
