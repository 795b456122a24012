// Arm and mode requests through PilotClient, against a stand-in propulsion: the requester reads
// its own answer from the status's recent answers, so an answer that another requester's answer
// replaced before this requester's status reader saw it still counts (a fresh `tritonz arm` over
// a lossy tether, while a running pilot tool also arms and disarms).
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <optional>

#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

// Answers each request, then at once a request of someone else's: the status that follows names
// the other request as the last one handled, and keeps ours among the recent answers.
class StandInPropulsion {
public:
    StandInPropulsion(Participant& p, bool accept, std::string refusal, bool armed_after)
        : accept_(accept), refusal_(std::move(refusal)), armed_after_(armed_after),
          status_(p.make_writer(topics::propulsion_status)),
          requests_(p.make_reader(topics::propulsion_arm, [this](const msg::ArmRequest& r) { answer(r); })) {}

private:
    void answer(const msg::ArmRequest& r) {
        msg::PropulsionStatus s;
        s.armed(armed_after_);
        msg::RequestAnswer ours;
        ours.request_id(r.request_id());
        ours.accepted(accept_);
        ours.refusal(accept_ ? "" : refusal_);
        msg::RequestAnswer theirs;
        theirs.request_id(r.request_id() + 2);
        theirs.accepted(true);
        s.recent_answers().push_back(ours);
        s.recent_answers().push_back(theirs);
        s.last_request_id(theirs.request_id());
        status_.publish(s);
    }

    bool accept_;
    std::string refusal_;
    bool armed_after_;
    Writer<msg::PropulsionStatus> status_;
    Reader<msg::ArmRequest> requests_;
};

TEST(PilotRequest, AnAnswerReplacedByAnotherRequestersStillCounts) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("request-answer");
    Participant vehicle(o);
    Participant topside(o);
    StandInPropulsion propulsion(vehicle, true, "", false);  // ours armed, theirs disarmed since
    PilotClient pilot(topside, msg::PILOT_SOURCE_TOPSIDE, "pilot-request-test");
    const auto r = pilot.arm(5s);
    EXPECT_EQ(r.outcome, RequestResult::Outcome::Accepted) << r.message;
    EXPECT_EQ(r.message, "armed");
}

TEST(PilotRequest, ARefusalIsTheAnswerEvenWhenTheStateSaysOtherwise) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("request-refusal");
    Participant vehicle(o);
    Participant topside(o);
    // Ours refused; the vehicle is armed anyway, by the other requester.
    StandInPropulsion propulsion(vehicle, false, "pilot input is not centred", true);
    PilotClient pilot(topside, msg::PILOT_SOURCE_TOPSIDE, "pilot-request-test");
    const auto r = pilot.arm(5s);
    EXPECT_EQ(r.outcome, RequestResult::Outcome::Refused) << r.message;
    EXPECT_EQ(r.message, "refused: pilot input is not centred");
}

// A propulsion heard by discovery but not matching (here: another vehicle's) is not reported as a
// propulsion that is not running.
TEST(PilotRequest, APropulsionHeardButNotMatchingIsNamedAsSuch) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("request-other");
    o.participant_name = "tritonz-propulsion";
    Participant vehicle(o);
    StandInPropulsion propulsion(vehicle, true, "", true);
    o.vehicle = testing::unique_vehicle("request-mine");
    o.participant_name = "tritonz-cli";
    Participant topside(o);
    PilotClient pilot(topside, msg::PILOT_SOURCE_TOPSIDE, "pilot-request-test");
    const auto started = std::chrono::steady_clock::now();
    // Reaching first (as a fresh CLI does): without DDS Security nothing extends the wait.
    RequestWait wait;
    wait.answer = 1500ms;
    wait.reach = 10s;
    const auto r = pilot.request({msg::ARM_ACTION_ARM}, wait, [] { return false; });
    const auto waited = std::chrono::steady_clock::now() - started;
    EXPECT_EQ(r.outcome, RequestResult::Outcome::NoPropulsion) << r.message;
    EXPECT_NE(r.message.find("no answer from the vehicle in 1."), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("tritonz-propulsion is heard on this link but its propulsion/arm does not match"),
              std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("it is not vehicle '" + o.vehicle + "'"), std::string::npos) << r.message;
    EXPECT_GE(waited, 1500ms);
    EXPECT_LT(waited, 5s);
}

TEST(PilotRequest, NoPropulsionHeardSaysItMayNotBeRunning) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("request-nobody");
    Participant topside(o);
    PilotClient pilot(topside, msg::PILOT_SOURCE_TOPSIDE, "pilot-request-test");
    const auto r = pilot.arm(300ms);
    EXPECT_EQ(r.outcome, RequestResult::Outcome::NoPropulsion) << r.message;
    EXPECT_NE(r.message.find("tritonz-propulsion is not running or not reachable"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace tritonz
