#pragma once
// Samples into MCAP files: one schema per type (its IDL), one channel per topic and vehicle, files
// split by size or time. State-class topics' latest samples open every file after the first, so
// each file alone shows the vehicle's state from its start. No DDS: the caller hands in bytes.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "tritonz/recording/mcap.hpp"

namespace tritonz::recording {

// What a channel is: metadata of the MCAP channel, and the key it is found by (topic, partition).
struct ChannelInfo {
    std::string topic;      // "propulsion/status"
    std::string type_name;  // "tritonz::msg::PropulsionStatus"
    std::string partition;  // "tritonz/rov1"
    std::string qos_class;  // "state"
    std::string writer;     // the writing participant's name, "" when not known yet
    bool carry_over = false;  // state class: its latest sample opens each new file
};

struct DiveOptions {
    // The path of file n (0, 1, ...): a split recording asks for the next when one is full.
    std::function<std::string(int index)> file_name;
    std::uint64_t split_bytes = 0;    // 0: no split by size
    std::uint64_t split_span_ns = 0;  // 0: no split by time (log time from a file's first message)
    // Disk space held beside each open file (FILE.reserve) and given back as it closes, so that a
    // full disk still leaves room for the summary (every schema's IDL and a chunk index a second:
    // about 70 kB plus 90 bytes a second). 0: none.
    std::uint64_t reserve_bytes = 1'000'000;
    WriterOptions mcap;
};

struct DiveFile {
    std::string path;
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0;
};

class DiveRecorder {
public:
    explicit DiveRecorder(DiveOptions options);  // opens file 0; throws McapError
    ~DiveRecorder();
    DiveRecorder(const DiveRecorder&) = delete;
    DiveRecorder& operator=(const DiveRecorder&) = delete;

    // Throws McapError when the file cannot take it (a full disk): close() then keeps what was
    // written readable.
    void record(const ChannelInfo& channel, std::span<const std::uint8_t> cdr, std::uint64_t log_time_ns,
                std::uint64_t publish_time_ns);
    void flush();
    // Writes the summary and closes the file; after a write error, closes what can be closed.
    void close();
    bool open() const { return writer_ != nullptr; }
    const std::vector<DiveFile>& files() const { return files_; }
    std::uint64_t messages() const;
    std::uint64_t current_file_bytes() const;

private:
    struct Key {
        std::string topic, partition;
        auto operator<=>(const Key&) const = default;
    };
    // Looked up once a sample: compared as views, not copied into a Key.
    struct KeyLess {
        using is_transparent = void;
        static std::pair<std::string_view, std::string_view> view(const Key& k) { return {k.topic, k.partition}; }
        static std::pair<std::string_view, std::string_view> view(const ChannelInfo& c) { return {c.topic, c.partition}; }
        template <class A, class B> bool operator()(const A& a, const B& b) const { return view(a) < view(b); }
    };
    struct Latest {
        ChannelInfo info;
        std::vector<std::uint8_t> bytes;
        std::uint64_t publish_time = 0;
    };
    void open_file(std::uint64_t log_time_ns);  // carried state is logged at this time
    void close_file();
    std::uint16_t channel_for(const ChannelInfo& info);

    DiveOptions options_;
    std::unique_ptr<FileSink> sink_;
    std::string reserve_path_;  // "" when none is held
    std::unique_ptr<Writer> writer_;
    std::map<std::string, std::uint16_t> schema_ids_;
    std::map<Key, std::uint16_t, KeyLess> channel_ids_;
    std::map<Key, Latest, KeyLess> carried_;
    std::vector<DiveFile> files_;
    std::optional<std::uint64_t> file_first_log_;
    int next_index_ = 0;
};

}  // namespace tritonz::recording
