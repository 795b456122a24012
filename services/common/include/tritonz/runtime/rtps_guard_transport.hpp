#pragma once
// The guard of tritonz/common/rtps_guard.hpp as a Fast DDS chaining transport: every datagram a
// network transport receives is checked before Fast DDS's parser sees it, and a malformed one is
// dropped whole, counted and logged at a bounded rate. ParticipantCore puts it in front of every
// network transport of every profile (shared memory stays as it is: only local processes reach it).

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <cstdint>
#include <memory>
#include <mutex>

#include "tritonz/common/bring_up_copies.hpp"
#include "tritonz/common/rtps_guard.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace tritonz {

// Datagrams the guard dropped since start, process-wide over every guarded transport (the drop
// log line also counts them per reason).
std::uint64_t rtps_datagrams_dropped();

class RtpsGuardTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
public:
    // secure: the participant runs DDS Security, so only protected traffic and the handshake pass (check_protected_only).
    explicit RtpsGuardTransportDescriptor(
        std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level, bool secure = false,
        BringUpParams bring_up = {});
    eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
    bool protected_only;
    BringUpParams bring_up;  // copies of small datagrams while a participant comes up (bring_up_copies.hpp)
};

class RtpsGuardTransport : public eprosima::fastdds::rtps::ChainingTransport {
public:
    explicit RtpsGuardTransport(const RtpsGuardTransportDescriptor& descriptor);
    ~RtpsGuardTransport() override;

    // The wrapped transport's: whoever inspects it (buffer sizes, whitelists) sees what it wraps.
    eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
        return low_level_transport_->get_configuration();
    }

    bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
              const eprosima::fastrtps::rtps::octet* send_buffer, std::uint32_t send_buffer_size,
              eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
              eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
              const std::chrono::steady_clock::time_point& timeout) override;

    void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
                 const eprosima::fastrtps::rtps::octet* receive_buffer, std::uint32_t receive_buffer_size,
                 const eprosima::fastrtps::rtps::Locator_t& local_locator,
                 const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;

private:
    const bool protected_only_;
    RtpsSequenceTracker sequences_;
    RtpsFragmentTracker fragments_;
    // Fast DDS 2.9 walks a new participant's proxy after releasing the PDP mutex (upstream PR
    // #4220): an announcement of the same participant on another receive thread (multicast and
    // unicast each have one) rewrote it under that walk. Announcements are handed over one at a time.
    std::mutex announcements_;
    std::mutex copies_mutex_;  // send() runs on every writer's thread, receive() on the receivers'
    BringUpCopies copies_;
};

// The bring-up copies a participant profile asks for, from its <propertiesPolicy>:
// tritonz.bring_up.copies (1-4; 1 is off), .window_s (1-60), .budget_kb (16-16384), .max_datagram
// (576-65500). A value that is not a number in range is an error naming the property.
BringUpParams bring_up_params(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// Replaces Fast DDS's built-in transports by the same pair (UDPv4, shared memory) with the guard
// in front of UDP, and wraps every network transport a profile declares. `secure`: the
// participant runs DDS Security, so the guards take only protected traffic and the handshake.
void guard_transports(eprosima::fastdds::dds::DomainParticipantQos& qos, bool secure = false);

// Drops shared memory: only the profile's network transports, or UDPv4 where it uses the built-in ones.
void udp_only(eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace tritonz
