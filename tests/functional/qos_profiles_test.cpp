// The shipped LAN profiles give each topic class the QoS of DESIGN.md section 2, vehicles are
// kept apart by partition, and broken profile files are refused with a reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {
namespace {

using namespace eprosima::fastdds::dds;
using namespace std::chrono_literals;

DdsOptions options(const std::string& vehicle) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle(vehicle);
    return o;
}

TEST(QosProfiles, EachClassGetsItsPolicies) {
    Participant p(options("qos"));
    auto command = p.make_writer(topics::pilot_command, WriterOptions{40});
    const auto cq = command.raw()->get_qos();
    EXPECT_EQ(cq.reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(cq.history().kind, KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(cq.history().depth, 1);
    EXPECT_EQ(cq.ownership().kind, EXCLUSIVE_OWNERSHIP_QOS);
    EXPECT_EQ(cq.ownership_strength().value, 40u);  // from code, over the profile's default
    EXPECT_EQ(cq.deadline().period.to_ns(), 200'000'000);
    // No lifespan: Fast DDS would judge it by the sender's clock (issue 13).
    EXPECT_EQ(cq.lifespan().duration, eprosima::fastrtps::c_TimeInfinite);

    auto request = p.make_writer(topics::propulsion_arm);
    EXPECT_EQ(request.raw()->get_qos().reliability().kind, RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(request.raw()->get_qos().durability().kind, VOLATILE_DURABILITY_QOS);

    auto state = p.make_writer(topics::propulsion_status);
    EXPECT_EQ(state.raw()->get_qos().reliability().kind, RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(state.raw()->get_qos().durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(state.raw()->get_qos().history().depth, 1);

    auto telemetry = p.make_writer(topics::sim_ground_truth);
    EXPECT_EQ(telemetry.raw()->get_qos().reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
    EXPECT_EQ(telemetry.raw()->get_qos().durability().kind, VOLATILE_DURABILITY_QOS);

    auto video = p.make_writer(topics::video_frame);
    EXPECT_EQ(video.raw()->get_qos().publish_mode().kind, ASYNCHRONOUS_PUBLISH_MODE);
    // The writer drops a frame queued for 500 ms, by its own clock; readers judge no stamps.
    EXPECT_EQ(video.raw()->get_qos().lifespan().duration.to_ns(), 500'000'000);
    auto video_reader = p.make_reader(topics::video_frame);
    EXPECT_EQ(video_reader.raw()->get_qos().lifespan().duration, eprosima::fastrtps::c_TimeInfinite);
    auto command_reader = p.make_reader(topics::pilot_command);
    EXPECT_EQ(command_reader.raw()->get_qos().lifespan().duration, eprosima::fastrtps::c_TimeInfinite);

    auto health = p.make_writer(topics::system_health);
    EXPECT_EQ(health.raw()->get_qos().liveliness().kind, AUTOMATIC_LIVELINESS_QOS);
    EXPECT_EQ(health.raw()->get_qos().liveliness().lease_duration.to_ns(), 1'000'000'000);
    EXPECT_EQ(health.raw()->get_qos().durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);

    PublisherQos pq;
    command.raw()->get_publisher()->get_qos(pq);
    ASSERT_EQ(pq.partition().names().size(), 1u);
    EXPECT_EQ(pq.partition().names()[0], "tritonz/" + testing::unique_vehicle("qos"));
}

TEST(QosProfiles, StateReachesALateJoiner) {
    Participant a(options("late"));
    auto writer = a.make_writer(topics::propulsion_status);
    msg::PropulsionStatus s;
    s.armed(true);
    writer.publish(s);
    std::this_thread::sleep_for(200ms);

    Participant b(options("late"));
    std::atomic<bool> armed{false};
    auto reader = b.make_reader(topics::propulsion_status, [&](const auto& got) { armed = got.armed(); });
    for (int i = 0; i < 100 && !armed; ++i) {
        std::this_thread::sleep_for(50ms);
    }
    EXPECT_TRUE(armed);
}

TEST(QosProfiles, VehiclesInOnePartitionOnlyMatchEachOther) {
    Participant a(options("alpha"));
    Participant b(options("bravo"));
    Participant a2(options("alpha"));
    auto writer = a.make_writer(topics::sim_ground_truth);
    auto other_vehicle = b.make_reader(topics::sim_ground_truth);
    auto same_vehicle = a2.make_reader(topics::sim_ground_truth);
    same_vehicle.wait_matched(2s);
    msg::VehicleState s;
    for (int i = 0; i < 20; ++i) {
        writer.publish(s);
        std::this_thread::sleep_for(20ms);
    }
    EXPECT_EQ(same_vehicle.matched_writers(), 1);
    EXPECT_GT(same_vehicle.samples_received(), 0u);
    EXPECT_EQ(other_vehicle.matched_writers(), 0);
    EXPECT_EQ(other_vehicle.samples_received(), 0u);
}

TEST(QosProfiles, BrokenAndMissingProfileFilesAreRefusedWithAReason) {
    const std::string broken = ::testing::TempDir() + "/broken_profiles.xml";
    std::ofstream(broken) << "<dds><profiles><participant profile_name=\"x\"><rtps>\n<oops></rtps></participant>";
    DdsOptions o = options("broken");
    o.profiles_file = broken;
    try {
        Participant p(o);
        FAIL() << "a broken profile file was accepted";
    } catch (const DdsError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("broken_profiles.xml' is not valid XML: Error=XML_ERROR"));
    }
    o.profiles_file = "/nonexistent/profiles.xml";
    try {
        Participant p(o);
        FAIL() << "a missing profile file was accepted";
    } catch (const DdsError& e) {
        EXPECT_STREQ(e.what(), "QoS profiles file '/nonexistent/profiles.xml' does not exist");
    }
}

TEST(QosProfiles, ShippedProfilesByNameAndFilesByPath) {
    EXPECT_TRUE(resolve_profiles_file("tether").ends_with("/profiles/tether.xml"));
    EXPECT_TRUE(std::filesystem::exists(resolve_profiles_file("tether")));
    EXPECT_EQ(resolve_profiles_file("lan"), default_profiles_file());
    EXPECT_EQ(resolve_profiles_file("./mine.xml"), "./mine.xml");
    try {
        resolve_profiles_file("tehter");
        FAIL() << "a misspelt profile name was accepted";
    } catch (const DdsError& e) {
        EXPECT_STREQ(e.what(), "unknown QoS profile 'tehter': use lan, tether or the path of an XML file");
    }
}

TEST(QosProfiles, PeersComeFromTheEnvironmentAndBadOnesAreRefused) {
    setenv("TRITONZ_PEERS", "192.168.2.2,,10.0.0.7", 1);
    const auto o = DdsOptions::from_environment();
    unsetenv("TRITONZ_PEERS");
    EXPECT_EQ(o.peers, (std::vector<std::string>{"192.168.2.2", "10.0.0.7"}));
    DdsOptions bad = options("peers");
    bad.peers = {"rov.local"};
    try {
        Participant p(bad);
        FAIL() << "a host name was accepted as a peer address";
    } catch (const DdsError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("TRITONZ_PEERS: 'rov.local' is not an IPv4 address"));
    }
}

TEST(QosProfiles, OwnAddressesComeFromTheEnvironmentAndAreWhereDiscoveryReachesUs) {
    setenv("TRITONZ_ADDRESSES", "127.0.0.1,,127.0.0.2", 1);
    DdsOptions o = options("addresses");
    unsetenv("TRITONZ_ADDRESSES");
    EXPECT_EQ(o.addresses, (std::vector<std::string>{"127.0.0.1", "127.0.0.2"}));
    Participant announced(o);
    auto writer = announced.make_writer(topics::sim_ground_truth);
    const auto& list = announced.raw()->get_qos().wire_protocol().builtin.metatrafficUnicastLocatorList;
    std::vector<std::string> got;
    for (const auto& l : list) got.push_back(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l));
    EXPECT_EQ(got, (std::vector<std::string>{"127.0.0.1", "127.0.0.2"}));
    o.addresses.clear();
    Participant other(o);  // finds it and hears it at those addresses
    auto reader = other.make_reader(topics::sim_ground_truth);
    EXPECT_TRUE(reader.wait_matched(5s));

    DdsOptions bad = options("addresses");
    bad.addresses = {"10.0.0.300"};
    try {
        Participant p(bad);
        FAIL() << "a malformed address was accepted";
    } catch (const DdsError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("TRITONZ_ADDRESSES: '10.0.0.300' is not an IPv4 address"));
    }
}

// Fast DDS 2.9's shared memory lets a process killed outright leave its port looking healthy to
// its peers, and its successor unheard (docs/tether.md, "Why neither profile uses shared memory").
TEST(QosProfiles, TheLanProfileIsUdpOnlyWithoutDataSharing) {
    Participant p(options("udp"));
    auto writer = p.make_writer(topics::propulsion_status);
    auto reader = p.make_reader(topics::propulsion_status);
    const auto transport = p.raw()->get_qos().transport();
    EXPECT_FALSE(transport.use_builtin_transports);
    ASSERT_FALSE(transport.user_transports.empty());
    for (const auto& d : transport.user_transports) {
        EXPECT_EQ(std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(d), nullptr);
    }
    EXPECT_EQ(writer.raw()->get_qos().data_sharing().kind(), OFF);
    EXPECT_EQ(reader.raw()->get_qos().data_sharing().kind(), OFF);
}

// Fast DDS 2.9's intraprocess delivery runs a reader of the same process inside write(), where its
// liveliness bookkeeping locks every reader of the participant: a propulsion writing its health
// while a pilot command's callback waited for the node froze for good (lan.xml). Through the
// transport, a local reader's callback runs on a receive thread, never on the writer's.
TEST(QosProfiles, AWriteNeverRunsALocalReadersCallbackOnTheWritersThread) {
    Participant p(options("intra"));
    std::promise<std::thread::id> callback_thread;
    std::atomic<bool> first{true};
    auto reader = p.make_reader(topics::propulsion_status, [&](const msg::PropulsionStatus&) {
        if (first.exchange(false)) {
            callback_thread.set_value(std::this_thread::get_id());
        }
    });
    auto writer = p.make_writer(topics::propulsion_status);
    ASSERT_TRUE(writer.wait_matched(5s));
    ASSERT_TRUE(reader.wait_matched(5s));
    msg::PropulsionStatus status;
    ASSERT_TRUE(writer.publish(status));
    auto seen = callback_thread.get_future();
    ASSERT_EQ(seen.wait_for(5s), std::future_status::ready) << "our own sample never reached our reader";
    EXPECT_NE(seen.get(), std::this_thread::get_id());
}

TEST(QosProfiles, BadVehicleNameIsRefused) {
    DdsOptions o = options("x");
    o.vehicle = "two words";
    EXPECT_THROW(Participant p(o), DdsError);
}

}  // namespace
}  // namespace tritonz
