/*
 * srm.hpp: the srm rule engine for C++ controllers (C++17), a header-only
 * wrapper of srm.h. Link with libsrm as for C.
 *
 *   srm::Robot robot("rules.srmb", seed);      // throws srm::Error
 *   int32_t range = robot.track_attr("Range");  // throws srm::Error if unknown
 *   every control step:
 *     robot.set_sensor(stall, 0);
 *     robot.clear_tracks();
 *     robot.push_track(track);                  // one value per track attribute
 *     robot.sort_tracks_by(range);
 *     if (auto d = robot.decide()) ...          // std::nullopt: stand still
 *     recording << robot.record(d, id, step);   // optional, for srmc replay
 *
 * A name the rules' vocabulary lacks throws srm::Error when bound; a bad id
 * or length in a step throws std::invalid_argument (a bug in the caller).
 * A step allocates nothing.
 */
#ifndef SRM_HPP
#define SRM_HPP

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "srm.h"

namespace srm {

/* A program that could not be loaded, or a name its vocabulary lacks. */
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/* What fired (see srm_decision). */
struct Decision {
    int32_t rule;
    int32_t action;
    std::optional<int32_t> witness; /* the track steered by, in percept order */
    const double *params;           /* owned by the robot */
    int32_t n_params;
};

/* One robot's rule engine; movable, not copyable. */
class Robot {
  public:
    explicit Robot(const std::string &path, uint64_t seed = 1) {
        char error[512];
        robot_ = srm_robot_open(path.c_str(), seed, error, sizeof error);
        if (!robot_)
            throw Error(error);
    }
    Robot(Robot &&other) noexcept : robot_(std::exchange(other.robot_, nullptr)) {}
    Robot &operator=(Robot &&other) noexcept {
        std::swap(robot_, other.robot_);
        return *this;
    }
    Robot(const Robot &) = delete;
    Robot &operator=(const Robot &) = delete;
    ~Robot() { srm_robot_free(robot_); }

    /* Binding by name, once at start. */
    int32_t sensor(const std::string &name) const {
        return bound(srm_sensor(robot_, name.c_str()), "sensor " + name);
    }
    int32_t track_attr(const std::string &name) const {
        return bound(srm_track_attr(robot_, name.c_str()), "track attribute " + name);
    }
    int32_t action(const std::string &name) const {
        return bound(srm_action(robot_, name.c_str()), "action " + name);
    }
    int32_t sensor_value(int32_t sensor, const std::string &value) const {
        return bound(srm_sensor_value(robot_, sensor, value.c_str()), "sensor value " + value);
    }
    int32_t track_value(int32_t attr, const std::string &value) const {
        return bound(srm_track_value(robot_, attr, value.c_str()), "track value " + value);
    }

    int32_t n_sensors() const { return srm_n_sensors(robot_); }
    int32_t n_track_attrs() const { return srm_n_track_attrs(robot_); }
    int32_t n_actions() const { return srm_n_actions(robot_); }
    int32_t n_rules() const { return srm_n_rules(robot_); }
    int32_t n_params(int32_t action) const { return checked(srm_n_params(robot_, action), "action"); }
    uint64_t vocab_hash() const { return srm_vocab_hash(robot_); }
    const char *rule_name(int32_t rule) const { return named(srm_rule_name(robot_, rule), "rule"); }
    const char *action_name(int32_t action) const {
        return named(srm_action_name(robot_, action), "action");
    }
    const char *param_name(int32_t action, int32_t param) const {
        return named(srm_param_name(robot_, action, param), "parameter");
    }

    /* Strengths: a robot that keeps learning may change them. */
    double strength(int32_t rule) const {
        checked(rule >= 0 && rule < n_rules() ? 0 : -1, "rule");
        return srm_strength(robot_, rule);
    }
    void set_strengths(const double *strengths, size_t n) {
        checked(srm_set_strengths(robot_, strengths, n), "number of strengths");
    }

    /* A control step. */
    void set_sensor(int32_t sensor, double value) {
        checked(srm_set_sensor(robot_, sensor, value), "sensor");
    }
    void clear_tracks() { srm_clear_tracks(robot_); }
    void push_track(const double *values, size_t n) {
        checked(srm_push_track(robot_, values, n), "number of track values");
    }
    template <size_t N> void push_track(const std::array<double, N> &values) {
        push_track(values.data(), N);
    }
    void sort_tracks_by(int32_t attr) {
        checked(srm_sort_tracks_by(robot_, attr), "track attribute");
    }
    int32_t n_tracks() const { return srm_n_tracks(robot_); }
    double track(int32_t track, int32_t attr) const {
        checked(track >= 0 && track < n_tracks() && attr >= 0 && attr < n_track_attrs() ? 0 : -1,
                "track or track attribute");
        return srm_track(robot_, track, attr);
    }
    std::optional<Decision> decide() {
        srm_decision d;
        if (srm_decide(robot_, &d) != 1)
            return std::nullopt;
        std::optional<int32_t> witness;
        if (d.witness >= 0)
            witness = d.witness;
        return Decision{d.rule, d.action, witness, d.params, d.n_params};
    }
    /* Whether the rule matched in the last decision (is in A(s)). */
    bool is_active(int32_t rule) const { return checked(srm_is_active(robot_, rule), "rule") == 1; }
    /* The recording line (with its '\n') of decision `d` on the percept as
     * filled, by robot `robot_id` at `step`, for `srmc replay`. Allocates
     * the string. */
    std::string record(const std::optional<Decision> &d, uint64_t robot_id, uint64_t step) const {
        srm_decision c{-1, -1, -1, 0, nullptr};
        if (d)
            c = srm_decision{d->rule, d->action, d->witness.value_or(-1), d->n_params, d->params};
        std::string line(4096, '\0');
        for (;;) {
            int64_t n = srm_record(robot_, robot_id, step, d ? &c : nullptr, line.data(), line.size());
            if (n < 0)
                throw std::invalid_argument("srm: no such decision of these rules");
            if (static_cast<uint64_t>(n) < line.size()) {
                line.resize(static_cast<size_t>(n));
                return line;
            }
            line.assign(static_cast<size_t>(n) + 1, '\0');
        }
    }

    /* The C handle, for the functions of srm.h. */
    srm_robot *get() const { return robot_; }

  private:
    static int32_t bound(int32_t id, const std::string &what) {
        if (id < 0)
            throw Error("the rules' vocabulary has no " + what);
        return id;
    }
    static int32_t checked(int32_t status, const char *what) {
        if (status < 0)
            throw std::invalid_argument(std::string("srm: no such ") + what);
        return status;
    }
    static const char *named(const char *name, const char *what) {
        if (!name)
            throw std::invalid_argument(std::string("srm: no such ") + what);
        return name;
    }

    srm_robot *robot_;
};

} // namespace srm

#endif /* SRM_HPP */
