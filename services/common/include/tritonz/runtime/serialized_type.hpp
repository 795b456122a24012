#pragma once
// A topic's samples as the bytes that travel: serialized CDR with its 4-byte encapsulation
// header, neither decoded nor encoded again. For the recorder (what arrived goes to the file as
// it is) and for playing a file back (what was recorded goes out as it was). The type keeps the
// real type's name, key and size bound, so it matches the real type's writers and readers.

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace tritonz {

struct SerializedSample {
    std::vector<std::uint8_t> bytes;
};

template <class Support>
class SerializedPubSubType final : public eprosima::fastdds::dds::TopicDataType {
public:
    SerializedPubSubType() {
        setName(real_.getName());
        m_typeSize = real_.m_typeSize;
        m_isGetKeyDefined = real_.m_isGetKeyDefined;
    }

    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
        const auto& bytes = static_cast<SerializedSample*>(data)->bytes;
        if (bytes.size() < 4 || bytes.size() > payload->max_size) {
            return false;
        }
        std::memcpy(payload->data, bytes.data(), bytes.size());
        payload->length = static_cast<std::uint32_t>(bytes.size());
        payload->encapsulation = (bytes[1] & 1) != 0 ? CDR_LE : CDR_BE;  // PLAIN_CDR 0x0000 / 0x0001
        return true;
    }

    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        auto& bytes = static_cast<SerializedSample*>(data)->bytes;
        bytes.assign(payload->data, payload->data + payload->length);
        return true;
    }

    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
        const auto n = static_cast<std::uint32_t>(static_cast<SerializedSample*>(data)->bytes.size());
        return [n] { return n; };
    }

    void* createData() override { return new SerializedSample(); }
    void deleteData(void* data) override { delete static_cast<SerializedSample*>(data); }

    // A keyed type's instance comes from its key fields: decode into the real type for them.
    bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
        if (!m_isGetKeyDefined) {
            return false;
        }
        const auto& bytes = static_cast<SerializedSample*>(data)->bytes;
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
        std::memcpy(payload.data, bytes.data(), bytes.size());
        payload.length = static_cast<std::uint32_t>(bytes.size());
        typename Support::type sample;
        // A type support of its own: the real one keeps its key in members, and one registration
        // serves every endpoint of the participant, from several threads.
        Support support;
        return support.deserialize(&payload, &sample) && support.getKey(&sample, handle, force_md5);
    }

private:
    Support real_;
};

}  // namespace tritonz
