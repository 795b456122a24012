#include "tritonz/runtime/rtps_guard_transport.hpp"

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/common/LocatorList.hpp>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>


namespace tritonz {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

namespace {

std::atomic<std::uint64_t> g_dropped{0};
std::array<std::atomic<std::uint64_t>, kRtpsDefectCount> g_dropped_by{};
std::atomic<std::uint64_t> g_dropped_at_last_log{0};
std::atomic<std::int64_t> g_last_log_ns{0};
// One line per interval at most, whatever the flood: a log is no place to count an attack.
constexpr std::chrono::seconds kLogInterval{5};

void report_drop(const RtpsVerdict& verdict, const Locator_t& remote, std::uint32_t size) {
    g_dropped_by[static_cast<std::size_t>(verdict.defect)].fetch_add(1);
    const std::uint64_t total = g_dropped.fetch_add(1) + 1;
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    std::int64_t last = g_last_log_ns.load();
    const std::int64_t interval = std::chrono::nanoseconds(kLogInterval).count();
    if (last != 0 && now - last < interval) return;
    if (!g_last_log_ns.compare_exchange_strong(last, now)) return;  // another thread logs this one
    const std::uint64_t since = total - g_dropped_at_last_log.exchange(total);
    std::string reasons;  // since start, per reason: what a flood or a misbehaving peer is made of
    for (std::size_t i = 1; i < kRtpsDefectCount; ++i) {
        if (const std::uint64_t n = g_dropped_by[i].load(); n > 0) {
            reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", n, defect_name(static_cast<RtpsDefect>(i)));
        }
    }
    spdlog::warn("dropped {} malformed RTPS datagram{} ({} in all: {}); last: {} bytes from {}:{}, {}", since,
                 since == 1 ? "" : "s", total, reasons, size, IPLocator::ip_to_string(remote),
                 IPLocator::getPhysicalPort(remote), verdict.describe());
}

bool is_shared_memory(const rtps::TransportDescriptorInterface* d) {
    return dynamic_cast<const rtps::SharedMemTransportDescriptor*>(d) != nullptr;
}

// The UDPv4 transport Fast DDS 2.9 builds for itself (RTPSParticipantImpl), with the profile's
// socket buffers.
std::shared_ptr<rtps::UDPv4TransportDescriptor> builtin_udp(const eprosima::fastdds::dds::TransportConfigQos& t) {
    auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = t.send_socket_buffer_size;
    udp->receiveBufferSize = t.listen_socket_buffer_size;
    return udp;
}

}  // namespace

std::uint64_t rtps_datagrams_dropped() { return g_dropped.load(); }

RtpsGuardTransportDescriptor::RtpsGuardTransportDescriptor(
    std::shared_ptr<rtps::TransportDescriptorInterface> low_level, bool secure, BringUpParams bring_up_params)
    : ChainingTransportDescriptor(std::move(low_level)), protected_only(secure), bring_up(bring_up_params) {}

rtps::TransportInterface* RtpsGuardTransportDescriptor::create_transport() const {
    return new RtpsGuardTransport(*this);
}

RtpsGuardTransport::RtpsGuardTransport(const RtpsGuardTransportDescriptor& descriptor)
    : ChainingTransport(descriptor),
      protected_only_(descriptor.protected_only),
      copies_(descriptor.bring_up, std::chrono::steady_clock::now().time_since_epoch()) {}

RtpsGuardTransport::~RtpsGuardTransport() {
    if (copies_.params().copies > 1) {
        const auto& s = copies_.stats();
        spdlog::debug("bring-up copies: {} datagrams sent {} times ({} KiB extra), {} sent once for a spent budget",
                      s.copied, copies_.params().copies, s.extra_bytes / 1024, s.over_budget);
    }
}

bool RtpsGuardTransport::send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource, const octet* send_buffer,
                              std::uint32_t send_buffer_size,
                              eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
                              eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
                              const std::chrono::steady_clock::time_point& timeout) {
    // Announcements are not copied: SPDP repeats them anyway (20 in a new participant's first 2 s,
    // then every 0.5 s), to every port a peer might use, which would spend a bring-up's budget
    // before its handshake starts.
    const auto addressee = protected_only_ ? handshake_addressee(send_buffer, send_buffer_size) : std::nullopt;
    if (!addressee && (copies_.params().copies <= 1 || announces_participant(send_buffer, send_buffer_size))) {
        return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                         destination_locators_end, timeout);
    }
    // The low-level send walks the iterators it is given: the destinations are kept so that each
    // copy gets its own pair.
    std::vector<Locator_t> destinations;
    for (auto& it = *destination_locators_begin; it != *destination_locators_end; ++it) {
        destinations.push_back(*it);
    }
    std::vector<Locator_t> udp_destinations;  // index for index with `endpoints`
    std::vector<Udp4Endpoint> endpoints;
    const auto find_endpoints = [&] {
        udp_destinations.clear();
        endpoints.clear();
        for (const auto& d : destinations) {
            if (d.kind == LOCATOR_KIND_UDPv4) {
                Udp4Endpoint e;
                std::copy(d.address + 12, d.address + 16, e.address.begin());
                e.port = d.port;
                endpoints.push_back(e);
                udp_destinations.push_back(d);
            }
        }
    };
    find_endpoints();
    std::vector<std::size_t> copied;
    {
        std::lock_guard lock(copies_mutex_);
        if (addressee) {
            // A handshake message goes to its addressee only: the 5 KB request or reply to every
            // participant on the link (2 addresses each, 3 copies in a bring-up) had filled the
            // tether's queue, and the addressee's copy was lost with the rest.
            const auto to = copies_.reaching(*addressee, endpoints);
            if (to.size() < endpoints.size()) {
                std::size_t udp = 0;
                std::erase_if(destinations, [&](const Locator_t& d) {
                    return d.kind == LOCATOR_KIND_UDPv4 && !std::binary_search(to.begin(), to.end(), udp++);
                });
                find_endpoints();
            }
            if (destinations.empty()) {
                return true;  // sent to another participant: it would have dropped it
            }
        }
        copied = copies_.copy_to(send_buffer_size, endpoints, std::chrono::steady_clock::now().time_since_epoch());
    }
    rtps::Locators begin(destinations.cbegin());
    rtps::Locators end(destinations.cend());
    bool sent = low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
    if (copied.empty()) {
        return sent;
    }
    std::vector<Locator_t> again;
    for (const auto i : copied) {
        again.push_back(udp_destinations[i]);
    }
    for (int i = 1; i < copies_.params().copies; ++i) {
        rtps::Locators again_begin(again.cbegin());
        rtps::Locators again_end(again.cend());
        sent = low_sender_resource->send(send_buffer, send_buffer_size, &again_begin, &again_end, timeout) && sent;
    }
    return sent;
}

void RtpsGuardTransport::receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
                                 std::uint32_t receive_buffer_size, const Locator_t& local_locator,
                                 const Locator_t& remote_locator) {
    RtpsVerdict verdict = check_rtps_datagram(receive_buffer, receive_buffer_size);
    const auto now = std::chrono::steady_clock::now();
    if (verdict.ok() && protected_only_) verdict = check_protected_only(receive_buffer, receive_buffer_size);
    if (verdict.ok()) verdict = sequences_.check(receive_buffer, receive_buffer_size, now);
    if (verdict.ok()) verdict = fragments_.check(receive_buffer, receive_buffer_size, now);
    if (!verdict.ok()) {
        report_drop(verdict, remote_locator, receive_buffer_size);
        return;
    }
    std::unique_lock one_at_a_time(announcements_, std::defer_lock);
    if (announces_participant(receive_buffer, receive_buffer_size)) {
        one_at_a_time.lock();
        // Also without copies under DDS Security: where each participant listens routes its
        // handshake messages (send).
        if (copies_.params().copies > 1 || protected_only_) {
            if (const auto a = announced_participant(receive_buffer, receive_buffer_size)) {
                std::vector<Udp4Endpoint> unicast;
                for (const auto& [address, port] : a->unicast) {
                    unicast.push_back({address, port});
                }
                std::array<std::uint8_t, 4> from{};
                if (remote_locator.kind == LOCATOR_KIND_UDPv4) {
                    std::copy(remote_locator.address + 12, remote_locator.address + 16, from.begin());
                }
                std::lock_guard lock(copies_mutex_);
                copies_.on_announcement(a->prefix, unicast, std::chrono::steady_clock::now().time_since_epoch(), from);
            }
        }
    }
    next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

BringUpParams bring_up_params(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
    BringUpParams p;
    const auto number = [&](const std::string& name, long lo, long hi, long fallback) {
        const std::string* value = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), name);
        if (value == nullptr) {
            return fallback;
        }
        std::size_t used = 0;
        long v = 0;
        try {
            v = std::stol(*value, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != value->size() || v < lo || v > hi) {
            throw std::invalid_argument(fmt::format("QoS profile property {}: must be a whole number from {} to {}, not '{}'",
                                                    name, lo, hi, *value));
        }
        return v;
    };
    p.copies = static_cast<int>(number("tritonz.bring_up.copies", 1, 4, p.copies));
    p.window = std::chrono::seconds(number("tritonz.bring_up.window_s", 1, 60, 10));
    p.budget_bytes = static_cast<std::size_t>(number("tritonz.bring_up.budget_kb", 16, 16384, 256)) * 1024;
    p.max_datagram = static_cast<std::size_t>(number("tritonz.bring_up.max_datagram", 576, 65500, 16384));
    return p;
}

void guard_transports(eprosima::fastdds::dds::DomainParticipantQos& qos, bool secure) {
    const BringUpParams bring_up = bring_up_params(qos);
    auto& transport = qos.transport();
    std::vector<std::shared_ptr<rtps::TransportDescriptorInterface>> guarded;
    for (auto& d : transport.user_transports) {
        if (is_shared_memory(d.get()) || dynamic_cast<RtpsGuardTransportDescriptor*>(d.get()) != nullptr) {
            guarded.push_back(d);
        } else {
            guarded.push_back(std::make_shared<RtpsGuardTransportDescriptor>(d, secure, bring_up));
        }
    }
    if (transport.use_builtin_transports) {
        // What Fast DDS 2.9 builds for itself: UDPv4, then shared memory with a segment twice
        // the larger socket buffer.
        auto udp = builtin_udp(transport);
        auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
        shm->segment_size(2 * std::max(transport.send_socket_buffer_size, transport.listen_socket_buffer_size));
        shm->max_message_size(udp->max_message_size());
        guarded.insert(guarded.begin(), shm);
        guarded.insert(guarded.begin(), std::make_shared<RtpsGuardTransportDescriptor>(udp, secure, bring_up));
        transport.use_builtin_transports = false;
    }
    transport.user_transports = std::move(guarded);
}

void udp_only(eprosima::fastdds::dds::DomainParticipantQos& qos) {
    auto& transport = qos.transport();
    std::erase_if(transport.user_transports, [](const auto& d) { return is_shared_memory(d.get()); });
    if (transport.use_builtin_transports) {
        transport.user_transports.insert(transport.user_transports.begin(), builtin_udp(transport));
        transport.use_builtin_transports = false;
    }
}

}  // namespace tritonz
