#include "tritonz/recording/dive_recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include "tritonz/recording/idl_schemas.hpp"

namespace tritonz::recording {

DiveRecorder::DiveRecorder(DiveOptions options) : options_(std::move(options)) { open_file(0); }

DiveRecorder::~DiveRecorder() {
    try {
        close();
    } catch (const McapError&) {
    }
}

void DiveRecorder::open_file(std::uint64_t log_time_ns) {
    const auto path = options_.file_name(next_index_++);
    sink_ = std::make_unique<FileSink>(path);
    if (options_.reserve_bytes > 0) {
        // Best effort: on a disk already too full for it, the file goes without.
        const auto reserve = path + ".reserve";
        const int fd = ::open(reserve.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd >= 0) {
            const bool held = ::posix_fallocate(fd, 0, static_cast<off_t>(options_.reserve_bytes)) == 0;
            ::close(fd);
            if (held) {
                reserve_path_ = reserve;
            } else {
                ::unlink(reserve.c_str());
            }
        }
    }
    writer_ = std::make_unique<Writer>(*sink_, options_.mcap);
    schema_ids_.clear();
    channel_ids_.clear();
    file_first_log_.reset();
    files_.push_back({path, 0, 0});
    // Each file stands alone: the vehicle's state as last heard opens it, logged as the file opens
    // (a status from minutes ago would stretch the file's span back to then) and published when it
    // was.
    for (const auto& [key, latest] : carried_) {
        writer_->write(channel_for(latest.info), log_time_ns, latest.publish_time, latest.bytes);
    }
    files_.back().messages = writer_->statistics().message_count;
}

void DiveRecorder::close_file() {
    if (!writer_) {
        return;
    }
    auto writer = std::move(writer_);
    auto sink = std::move(sink_);
    if (!reserve_path_.empty()) {
        ::unlink(reserve_path_.c_str());  // the room the summary may need on a full disk
        reserve_path_.clear();
    }
    std::string error;
    try {
        writer->close();
    } catch (const McapError& e) {
        error = e.what();
    }
    files_.back().bytes = writer->size();
    files_.back().messages = writer->statistics().message_count;  // what the file holds, after any rollback
    sink->close();
    if (!error.empty()) {
        throw McapError(error);
    }
}

std::uint16_t DiveRecorder::channel_for(const ChannelInfo& info) {
    if (const auto it = channel_ids_.find(info); it != channel_ids_.end()) {
        return it->second;
    }
    const Key key{info.topic, info.partition};
    auto schema = schema_ids_.find(info.type_name);
    if (schema == schema_ids_.end()) {
        const auto* idl = idl_schema(info.type_name);
        const auto id = idl ? writer_->add_schema(info.type_name, "omgidl", *idl) : writer_->add_schema(info.type_name, "", "");
        schema = schema_ids_.emplace(info.type_name, id).first;
    }
    std::map<std::string, std::string> metadata{{"partition", info.partition}, {"qos_class", info.qos_class}};
    if (!info.writer.empty()) {
        metadata["writer"] = info.writer;
    }
    const auto id = writer_->add_channel(schema->second, info.topic, "cdr", metadata);
    channel_ids_.emplace(key, id);
    return id;
}

void DiveRecorder::record(const ChannelInfo& channel, std::span<const std::uint8_t> cdr, std::uint64_t log_time_ns,
                          std::uint64_t publish_time_ns) {
    if (!writer_) {
        throw McapError("the recording is closed");
    }
    const bool full_by_size = options_.split_bytes != 0 && writer_->size() >= options_.split_bytes;
    const bool full_by_time = options_.split_span_ns != 0 && file_first_log_ && log_time_ns > *file_first_log_ &&
                              log_time_ns - *file_first_log_ >= options_.split_span_ns;
    if (full_by_size || full_by_time) {
        close_file();
        open_file(log_time_ns);
    }
    if (!file_first_log_) {
        file_first_log_ = log_time_ns;
    }
    writer_->write(channel_for(channel), log_time_ns, publish_time_ns, cdr);
    files_.back().messages = writer_->statistics().message_count;
    if (channel.carry_over) {
        auto it = carried_.find(channel);
        if (it == carried_.end()) {
            it = carried_.emplace(Key{channel.topic, channel.partition}, Latest{}).first;
        }
        auto& latest = it->second;
        latest.info = channel;
        latest.bytes.assign(cdr.begin(), cdr.end());
        latest.publish_time = publish_time_ns;
    }
}

void DiveRecorder::flush() {
    if (writer_) {
        writer_->flush();
    }
}

void DiveRecorder::close() { close_file(); }

std::uint64_t DiveRecorder::messages() const {
    std::uint64_t n = 0;
    for (const auto& f : files_) {
        n += f.messages;
    }
    return n;
}

std::uint64_t DiveRecorder::current_file_bytes() const { return writer_ ? writer_->size() : 0; }

}  // namespace tritonz::recording
