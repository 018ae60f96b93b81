/*
 * srm.h: the srm rule engine for robot controllers in C and C++.
 *
 * Link with libsrm (cargo build --release -p srm-capi: target/release/
 * libsrm.a, or libsrm.so). A robot runs the rules that `srmc build
 * rules.srm -o rules.srmb` compiled, exactly as the simulator does:
 *
 *   srm_robot *robot = srm_robot_open("rules.srmb", seed, err, sizeof err);
 *   bind ids by name once: srm_sensor, srm_track_attr, srm_track_value,
 *   srm_action (-1: the rules' vocabulary lacks the name);
 *   every control step:
 *     srm_set_sensor(...) for each own sensor;
 *     srm_clear_tracks, srm_push_track for each tracked object,
 *     srm_sort_tracks_by(robot, range) to put the nearest first;
 *     srm_decide(robot, &d): 1 a rule fired, 0 none matches (stand still).
 *     optionally srm_record(robot, id, step, fired ? &d : NULL, buf, len)
 *     and write buf to a recording file, for `srmc replay`;
 *   srm_robot_free(robot);
 *
 * Readings are in the vocabulary's units (stdlib/pioneer3at.srm: metres,
 * degrees); a bool is 0 or 1, an enum value its code (srm_sensor_value,
 * srm_track_value). A reading beyond its declared range counts as the
 * nearest bound. Ids are int32_t: a function given an id out of range, or
 * a NULL pointer, returns -1 (NULL, NaN) and changes nothing. Strings
 * returned live as long as the robot. A robot is used by one thread at a
 * time; several robots may run on several threads. srm_decide allocates
 * nothing.
 */
#ifndef SRM_H
#define SRM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One robot's engine: a program, its percept, working memory and the
 * stream that breaks ties between equally strong rules. */
typedef struct srm_robot srm_robot;

/* What fired. */
typedef struct srm_decision {
    int32_t rule;          /* the rule that fired (srm_rule_name) */
    int32_t action;        /* its action's id (srm_action_name) */
    int32_t witness;       /* the track steered by, as pushed and sorted; -1: none */
    int32_t n_params;      /* the action's parameters (srm_param_name) */
    const double *params;  /* n_params values, owned by the robot */
} srm_decision;

/* Loading: NULL on failure, with the reason, NUL-terminated, in `error`
 * (error_len bytes; may be NULL). Ties break by a ChaCha8 stream seeded
 * with `seed`. srm_robot_load reads the bytes at load and keeps nothing
 * of them. A library built without the standard library (for a
 * microcontroller) has no srm_robot_open: load the bytes `srmc build
 * RULES.srm -o rules.h` compiles into the firmware. */
srm_robot *srm_robot_open(const char *path, uint64_t seed, char *error, size_t error_len);
srm_robot *srm_robot_load(const uint8_t *bytes, size_t len, uint64_t seed, char *error,
                          size_t error_len);
void srm_robot_free(srm_robot *robot);

/* The vocabulary the rules were compiled against. */
int32_t srm_sensor(const srm_robot *robot, const char *name);
int32_t srm_track_attr(const srm_robot *robot, const char *name);
int32_t srm_action(const srm_robot *robot, const char *name);
int32_t srm_sensor_value(const srm_robot *robot, int32_t sensor, const char *value);
int32_t srm_track_value(const srm_robot *robot, int32_t attr, const char *value);
int32_t srm_n_sensors(const srm_robot *robot);
int32_t srm_n_track_attrs(const srm_robot *robot);
int32_t srm_n_actions(const srm_robot *robot);
int32_t srm_n_params(const srm_robot *robot, int32_t action);
const char *srm_action_name(const srm_robot *robot, int32_t action);
const char *srm_param_name(const srm_robot *robot, int32_t action, int32_t param);
uint64_t srm_vocab_hash(const srm_robot *robot);

/* The rules. */
int32_t srm_n_rules(const srm_robot *robot);
const char *srm_rule_name(const srm_robot *robot, int32_t rule);
double srm_strength(const srm_robot *robot, int32_t rule);
/* New strengths, one per rule (a robot that keeps learning): 0, or -1. */
int srm_set_strengths(srm_robot *robot, const double *strengths, size_t n);

/* A control step. Each returns 0, or -1 for a bad id or length. */
int srm_set_sensor(srm_robot *robot, int32_t sensor, double value);
void srm_clear_tracks(srm_robot *robot);
int srm_push_track(srm_robot *robot, const double *values, size_t n);
int srm_sort_tracks_by(srm_robot *robot, int32_t attr);
int32_t srm_n_tracks(const srm_robot *robot);
/* Attribute `attr` of track `track` in percept order (after sorting), as
 * the witness of a decision indexes it; NaN for no such track. */
double srm_track(const srm_robot *robot, int32_t track, int32_t attr);
/* 1: a rule fired, written to *out; 0: no rule matches; -1: NULL argument. */
int srm_decide(srm_robot *robot, srm_decision *out);
/* Whether the rule matched in the last decision (is in the active set): 1,
 * 0, or -1 for no such rule. */
int srm_is_active(const srm_robot *robot, int32_t rule);

/* Recording, for `srmc replay` to run other rules on what the robot saw:
 * the percept as filled and the decision `d` (NULL: no rule matched) by
 * robot `robot_id` at `step`, as one JSON line ending in '\n', written into
 * the `len` bytes at `buf` NUL-terminated, as snprintf does: returns the
 * line's length without the NUL, whole in `buf` only if less than `len`
 * (else call again with a larger buffer; 4096 bytes hold some 40 tracks).
 * -1 for a NULL robot or a decision that is not one of its rules with its
 * action and a track of the percept. Allocates nothing. */
int64_t srm_record(const srm_robot *robot, uint64_t robot_id, uint64_t step,
                   const srm_decision *d, char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* SRM_H */
