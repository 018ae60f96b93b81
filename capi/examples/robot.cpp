/*
 * A robot controller in C++ on the srm rule engine, the twin of robot.c:
 * bind the vocabulary by name once, then each control step fill the percept
 * and decide.
 *
 *   cargo build --release -p srm-capi
 *   c++ -std=c++17 -Icapi/include capi/examples/robot.cpp target/release/libsrm.a \
 *       -lm -lpthread -ldl -o robot
 *   cargo run --release -p srmc -- build stdlib/apriori.srm -o apriori.srmb
 *   ./robot apriori.srmb [run.jsonl]
 *
 * Given a second file, each decision is recorded there with its percept
 * (Robot::record), for `srmc replay OTHER.srm run.jsonl`.
 * The readings are made up (a real controller reads them from its laser,
 * camera and bumpers): a wall and a target ahead; the target closer, with
 * a robot beside it; the target in the gripper.
 */
#include <array>
#include <cstdio>
#include <fstream>
#include <vector>

#include "srm.hpp"

namespace {

/* An object the robot tracks this step. */
struct Sighting {
    double range, bearing;
    int32_t identity;
};

/* The controller: ids bound once at start (srm::Error if the rules'
 * vocabulary lacks one), then one step per control cycle. */
class Controller {
  public:
    explicit Controller(srm::Robot &robot)
        : robot_(robot), stall_(robot.sensor("Stall")),
          in_gripper_(robot.sensor("Target_in_gripper")), n_tracks_(robot.sensor("No_of_tracks")),
          range_(robot.track_attr("Range")), bearing_(robot.track_attr("Bearing")),
          orientation_(robot.track_attr("Orientation")), identity_(robot.track_attr("Identity")) {
        if (robot.n_track_attrs() != 4)
            throw srm::Error("this controller knows 4 track attributes");
    }

    int32_t kind(const char *value) const { return robot_.track_value(identity_, value); }
    void record_to(std::ofstream *recording) { recording_ = recording; }

    /* One control step: the percept in, the action out (here: printed), and
     * with a recording, the decision and its percept as a line of it. */
    void step(bool stall, bool in_gripper, const std::vector<Sighting> &seen) {
        robot_.set_sensor(stall_, stall);
        robot_.set_sensor(in_gripper_, in_gripper);
        robot_.set_sensor(n_tracks_, static_cast<double>(seen.size()));
        robot_.clear_tracks();
        for (const Sighting &s : seen) {
            std::array<double, 4> track{};
            track[range_] = s.range;
            track[bearing_] = s.bearing;
            track[orientation_] = 0;
            track[identity_] = s.identity;
            robot_.push_track(track);
        }
        robot_.sort_tracks_by(range_);

        auto d = robot_.decide();
        if (recording_)
            *recording_ << robot_.record(d, 0, steps_);
        steps_++;
        if (!d) {
            std::printf("no rule matches: stand still\n");
            return;
        }
        std::printf("%s: %s", robot_.rule_name(d->rule), robot_.action_name(d->action));
        for (int32_t p = 0; p < d->n_params; p++)
            std::printf("%s%s = %g", p ? ", " : " (", robot_.param_name(d->action, p), d->params[p]);
        if (d->n_params)
            std::printf(")");
        /* The track that made the rule match: the one to steer to or away from. */
        if (d->witness)
            std::printf(", by the track %g m away at %g deg", robot_.track(*d->witness, range_),
                        robot_.track(*d->witness, bearing_));
        std::printf("\n");
    }

  private:
    srm::Robot &robot_;
    int32_t stall_, in_gripper_, n_tracks_;
    int32_t range_, bearing_, orientation_, identity_;
    std::ofstream *recording_ = nullptr;
    uint64_t steps_ = 0;
};

} // namespace

int main(int argc, char **argv) {
    if (argc != 2 && argc != 3) {
        std::fprintf(stderr, "usage: %s RULES.srmb [RECORDING.jsonl]\n", argv[0]);
        return 2;
    }
    try {
        srm::Robot robot(argv[1], 1);
        Controller controller(robot);
        std::ofstream recording;
        if (argc == 3) {
            recording.open(argv[2]);
            if (!recording)
                throw srm::Error(std::string("cannot write ") + argv[2]);
            controller.record_to(&recording);
        }
        std::printf("%d rules\n", robot.n_rules());
        int32_t obstacle = controller.kind("Obstacle"), target = controller.kind("Target");
        controller.step(false, false, {{3.5, 10, obstacle}, {2.0, -20, target}});
        controller.step(false, false, {{0.9, 25, controller.kind("Robot")}, {0.5, -5, target}});
        controller.step(false, true, {});
    } catch (const srm::Error &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
