#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mcap_bytes.hpp"
#include "tritonz/recording/mcap.hpp"

namespace tritonz::recording {

using detail::Out;
using detail::record;

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
    // zlib takes uInt lengths: feed a large span in pieces.
    while (!bytes.empty()) {
        const auto n = std::min<std::size_t>(bytes.size(), 1U << 30);
        crc = static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(n)));
        bytes = bytes.subspan(n);
    }
    return crc;
}

FileSink::FileSink(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        throw McapError("cannot create " + path + ": " + std::strerror(errno));
    }
}

FileSink::~FileSink() {
    if (fd_ >= 0) {
        try {
            close();
        } catch (const McapError&) {
        }
    }
}

void FileSink::write(std::span<const std::uint8_t> bytes) {
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
    if (buffer_.size() >= 256 * 1024) {
        flush();
    }
}

void FileSink::flush() {
    std::size_t done = 0;
    while (done < buffer_.size()) {
        const auto n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            const std::string why = n < 0 ? std::strerror(errno) : "nothing written";
            buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(done));
            throw McapError("cannot write " + path_ + ": " + why);
        }
        done += static_cast<std::size_t>(n);
        written_ += static_cast<std::uint64_t>(n);
    }
    buffer_.clear();
}

bool FileSink::truncate(std::uint64_t size) {
    buffer_.clear();
    if (size > written_) {
        return false;  // those bytes never reached the file: cutting "back" would grow it with zeros
    }
    if (::ftruncate(fd_, static_cast<off_t>(size)) != 0 || ::lseek(fd_, static_cast<off_t>(size), SEEK_SET) < 0) {
        return false;
    }
    written_ = size;
    return true;
}

void FileSink::close() {
    if (fd_ < 0) {
        return;
    }
    std::string error;
    try {
        flush();
    } catch (const McapError& e) {
        error = e.what();
    }
    if (::fsync(fd_) != 0 && error.empty() && errno != EINVAL) {
        error = "cannot sync " + path_ + ": " + std::strerror(errno);
    }
    ::close(fd_);
    fd_ = -1;
    if (!error.empty()) {
        throw McapError(error);
    }
}

Writer::Writer(ByteSink& sink, WriterOptions options) : sink_(sink), options_(std::move(options)) {
    emit(kMagic);
    Out h;
    h.str(options_.profile);
    h.str(options_.library);
    emit(record(Opcode::Header, h));
    sink_.flush();  // committed means in the file: a rollback never cuts into the header
    commit();
}

void Writer::commit() {
    committed_offset_ = offset_;
    committed_crc_ = data_crc_;
    committed_stats_ = stats_;
    committed_schemas_ = schemas_.size();
    committed_channels_ = channels_.size();
}

void Writer::rollback() {
    if (!sink_.truncate(committed_offset_)) {
        // What follows would land after half-written bytes, where no index points.
        broken_ = true;
    }
    offset_ = committed_offset_;
    data_crc_ = committed_crc_;
    stats_ = committed_stats_;
    schemas_.resize(committed_schemas_);
    channels_.resize(committed_channels_);
    chunk_.clear();
    chunk_index_entries_.clear();
}

Writer::~Writer() = default;

void Writer::emit(std::span<const std::uint8_t> bytes) {
    sink_.write(bytes);
    data_crc_ = crc32(bytes, data_crc_);
    offset_ += bytes.size();
}

namespace {
Out schema_content(const Schema& s) {
    Out o;
    o.u16(s.id);
    o.str(s.name);
    o.str(s.encoding);
    o.str(s.data);  // bytes with a u32 length, as a string is
    return o;
}
Out channel_content(const Channel& c) {
    Out o;
    o.u16(c.id);
    o.u16(c.schema_id);
    o.str(c.topic);
    o.str(c.message_encoding);
    o.string_map(c.metadata);
    return o;
}
}  // namespace

void Writer::emit_outside_chunks(const std::vector<std::uint8_t>& rec) {
    try {
        emit(rec);
        sink_.flush();
    } catch (const McapError&) {
        rollback();
        throw;
    }
    committed_offset_ = offset_;
    committed_crc_ = data_crc_;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
    // Ids start at 1: a schema id of 0 means "no schema" in a channel.
    Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
    // Into the file at once, so it comes before the chunk of the first message that uses it: the
    // open chunk's messages are already counted, so only this record's bytes may roll back.
    schemas_.push_back(s);
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    emit_outside_chunks(record(Opcode::Schema, schema_content(s)));
    committed_schemas_ = schemas_.size();
    committed_stats_.schema_count = stats_.schema_count;
    return s.id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
    Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
    channels_.push_back(c);
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    stats_.channel_message_counts[c.id] = 0;
    emit_outside_chunks(record(Opcode::Channel, channel_content(c)));
    committed_channels_ = channels_.size();
    committed_stats_.channel_count = stats_.channel_count;
    committed_stats_.channel_message_counts[c.id] = 0;
    return c.id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                   std::span<const std::uint8_t> data) {
    if (closed_) {
        throw McapError("write after close");
    }
    if (broken_) {
        throw McapError("the file could not be cut back after a failed write: nothing more goes into it");
    }
    if (channel_id >= channels_.size()) {
        throw McapError("write to channel " + std::to_string(channel_id) + ", which was never added");
    }
    if (!chunk_.empty() && (chunk_.size() >= options_.chunk_size ||
                            (log_time > chunk_start_time_ && log_time - chunk_start_time_ >= options_.chunk_span_ns))) {
        close_chunk();
    }
    if (chunk_.empty()) {
        chunk_start_time_ = log_time;
        chunk_end_time_ = log_time;
    }
    chunk_start_time_ = std::min(chunk_start_time_, log_time);
    chunk_end_time_ = std::max(chunk_end_time_, log_time);
    chunk_index_entries_[channel_id].emplace_back(log_time, chunk_.size());
    // Straight into the chunk: a video frame is copied once here, not through a record of its own.
    Out head;
    head.u8(static_cast<std::uint8_t>(Opcode::Message));
    head.u64(2 + 4 + 8 + 8 + data.size());
    head.u16(channel_id);
    head.u32(++sequences_[channel_id]);
    head.u64(log_time);
    head.u64(publish_time);
    chunk_.insert(chunk_.end(), head.bytes.begin(), head.bytes.end());
    chunk_.insert(chunk_.end(), data.begin(), data.end());

    if (stats_.message_count == 0) {
        stats_.message_start_time = log_time;
        stats_.message_end_time = log_time;
    }
    ++stats_.message_count;
    ++stats_.channel_message_counts[channel_id];
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
}

void Writer::close_chunk() {
    if (chunk_.empty()) {
        return;
    }
    std::vector<std::uint8_t> packed;
    std::string compression;
    if (options_.compression == Compression::Zstd) {
        packed.resize(ZSTD_compressBound(chunk_.size()));
        const auto n = ZSTD_compress(packed.data(), packed.size(), chunk_.data(), chunk_.size(), 1);
        if (ZSTD_isError(n)) {
            throw McapError(std::string("zstd: ") + ZSTD_getErrorName(n));
        }
        packed.resize(n);
        compression = "zstd";
    } else {
        packed = chunk_;
    }
    Out c;
    c.u64(chunk_start_time_);
    c.u64(chunk_end_time_);
    c.u64(chunk_.size());
    c.u32(crc32(chunk_));
    c.str(compression);
    c.u64(packed.size());
    c.raw(packed);
    ChunkIndex index;
    index.message_start_time = chunk_start_time_;
    index.message_end_time = chunk_end_time_;
    index.chunk_start_offset = offset_;
    const auto chunk_record = record(Opcode::Chunk, c);
    index.chunk_length = chunk_record.size();
    index.compression = compression;
    index.compressed_size = packed.size();
    index.uncompressed_size = chunk_.size();
    try {
        emit(chunk_record);
        const auto indexes_start = offset_;
        for (const auto& [channel, entries] : chunk_index_entries_) {
            Out mi;
            mi.u16(channel);
            mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
            for (const auto& [time, at] : entries) {
                mi.u64(time);
                mi.u64(at);
            }
            index.message_index_offsets[channel] = offset_;
            emit(record(Opcode::MessageIndex, mi));
        }
        index.message_index_length = offset_ - indexes_start;
        sink_.flush();
    } catch (const McapError&) {
        rollback();  // this chunk's messages are lost; the file ends with the one before
        throw;
    }
    chunk_indexes_.push_back(std::move(index));
    stats_.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
    chunk_.clear();
    chunk_index_entries_.clear();
    commit();
}

void Writer::flush() {
    close_chunk();
    sink_.flush();
}

std::uint64_t Writer::size() const { return offset_ + chunk_.size(); }

void Writer::close() {
    if (closed_) {
        return;
    }
    closed_ = true;
    try {
        close_chunk();
    } catch (const McapError&) {
        rollback();  // the open chunk did not fit (or compress): the summary of what did may still
    }
    if (broken_) {
        throw McapError("the file could not be cut back after a failed write: it reads back to its last whole chunk");
    }
    try {
        write_summary();
    } catch (const McapError&) {
        rollback();  // no summary: the file reads back to its last chunk (bag repair)
        throw;
    }
}

void Writer::write_summary() {
    Out de;
    de.u32(data_crc_);
    emit(record(Opcode::DataEnd, de));

    // The summary: each group's records together, then an offset per group.
    const auto summary_start = offset_;
    std::uint32_t crc = 0;
    auto put = [&](const std::vector<std::uint8_t>& bytes) {
        sink_.write(bytes);
        crc = crc32(bytes, crc);
        offset_ += bytes.size();
    };
    struct Group {
        Opcode op;
        std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Opcode op, const std::vector<std::vector<std::uint8_t>>& records) {
        if (records.empty()) {
            return;
        }
        const auto start = offset_;
        for (const auto& r : records) {
            put(r);
        }
        groups.push_back({op, start, offset_ - start});
    };
    std::vector<std::vector<std::uint8_t>> recs;
    for (const auto& s : schemas_) {
        recs.push_back(record(Opcode::Schema, schema_content(s)));
    }
    group(Opcode::Schema, recs);
    recs.clear();
    for (const auto& ch : channels_) {
        recs.push_back(record(Opcode::Channel, channel_content(ch)));
    }
    group(Opcode::Channel, recs);
    Out st;
    st.u64(stats_.message_count);
    st.u16(stats_.schema_count);
    st.u32(stats_.channel_count);
    st.u32(stats_.attachment_count);
    st.u32(stats_.metadata_count);
    st.u32(stats_.chunk_count);
    st.u64(stats_.message_start_time);
    st.u64(stats_.message_end_time);
    st.count_map(stats_.channel_message_counts);
    group(Opcode::Statistics, {record(Opcode::Statistics, st)});
    recs.clear();
    for (const auto& ci : chunk_indexes_) {
        Out o;
        o.u64(ci.message_start_time);
        o.u64(ci.message_end_time);
        o.u64(ci.chunk_start_offset);
        o.u64(ci.chunk_length);
        o.count_map(ci.message_index_offsets);
        o.u64(ci.message_index_length);
        o.str(ci.compression);
        o.u64(ci.compressed_size);
        o.u64(ci.uncompressed_size);
        recs.push_back(record(Opcode::ChunkIndex, o));
    }
    group(Opcode::ChunkIndex, recs);
    const auto summary_offset_start = offset_;
    for (const auto& g : groups) {
        Out so;
        so.u8(static_cast<std::uint8_t>(g.op));
        so.u64(g.start);
        so.u64(g.length);
        put(record(Opcode::SummaryOffset, so));
    }
    // The footer's CRC covers the summary and summary-offset sections and the footer up to itself.
    Out f;
    f.u64(summary_start);
    f.u64(summary_offset_start);
    Out head;
    head.u8(static_cast<std::uint8_t>(Opcode::Footer));
    head.u64(20);
    head.raw(f.bytes);
    crc = crc32(head.bytes, crc);
    head.u32(crc);
    sink_.write(head.bytes);
    sink_.write(kMagic);
    offset_ += head.bytes.size() + sizeof(kMagic);
    sink_.flush();
}

}  // namespace tritonz::recording
