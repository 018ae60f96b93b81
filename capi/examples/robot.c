/*
 * A robot controller in C on the srm rule engine: bind the vocabulary by
 * name once, then each control step fill the percept and decide.
 *
 *   cargo build --release -p srm-capi
 *   cc -Icapi/include capi/examples/robot.c target/release/libsrm.a -lm -lpthread -ldl -o robot
 *   cargo run --release -p srmc -- build stdlib/apriori.srm -o apriori.srmb
 *   ./robot apriori.srmb [run.jsonl]
 *
 * Given a second file, each decision is recorded there with its percept
 * (srm_record), for `srmc replay OTHER.srm run.jsonl` to run other rules on.
 *
 * Built with -DSRM_EMBEDDED, the rules are compiled in, as a firmware
 * without files has them, and loaded from memory (srm_robot_load); the
 * arguments are then only [run.jsonl]:
 *
 *   cargo run --release -p srmc -- build stdlib/apriori.srm -o rules.h
 *   cc -DSRM_EMBEDDED -I. -Icapi/include capi/examples/robot.c target/release/libsrm.a \
 *     -lm -lpthread -ldl -o robot
 *
 * That is how it runs on a microcontroller, with libsrm.a built for it
 * without the standard library (README.md, "On a robot"); there the steps
 * would print to a serial port.
 *
 * The readings are made up (a real controller reads them from its laser,
 * camera and bumpers): a wall and a target ahead; the target closer, with
 * a robot beside it; the target in the gripper.
 */
#include <stdio.h>
#include <stdlib.h>

#include "srm.h"

/* The rules, ties broken by a stream of seed 1: compiled in, or read from
 * the file the first argument names. */
#ifdef SRM_EMBEDDED
#include "rules.h" /* srmc build RULES.srm -o rules.h: the array rules_srmb */
#define USAGE "[RECORDING.jsonl]"
#define N_ARGS 0
static srm_robot *open_rules(char **argv, char *error, size_t len) {
    (void)argv;
    return srm_robot_load(rules_srmb, sizeof rules_srmb, 1, error, len);
}
#else
#define USAGE "RULES.srmb [RECORDING.jsonl]"
#define N_ARGS 1
static srm_robot *open_rules(char **argv, char *error, size_t len) {
    return srm_robot_open(argv[1], 1, error, len);
}
#endif

/* The ids this controller uses, bound once at start. */
struct bindings {
    int32_t stall, in_gripper, n_tracks;           /* own sensors */
    int32_t range, bearing, orientation, identity; /* track attributes */
    int32_t robot, target, obstacle;               /* Identity values */
};

/* An object the robot tracks this step. */
struct sighting {
    double range, bearing;
    int32_t identity;
};

static int32_t must(int32_t id, const char *what) {
    if (id < 0) {
        fprintf(stderr, "error: the rules' vocabulary has no %s\n", what);
        exit(1);
    }
    return id;
}

static struct bindings bind(const srm_robot *r) {
    struct bindings b;
    b.stall = must(srm_sensor(r, "Stall"), "sensor Stall");
    b.in_gripper = must(srm_sensor(r, "Target_in_gripper"), "sensor Target_in_gripper");
    b.n_tracks = must(srm_sensor(r, "No_of_tracks"), "sensor No_of_tracks");
    b.range = must(srm_track_attr(r, "Range"), "track attribute Range");
    b.bearing = must(srm_track_attr(r, "Bearing"), "track attribute Bearing");
    b.orientation = must(srm_track_attr(r, "Orientation"), "track attribute Orientation");
    b.identity = must(srm_track_attr(r, "Identity"), "track attribute Identity");
    b.robot = must(srm_track_value(r, b.identity, "Robot"), "Identity Robot");
    b.target = must(srm_track_value(r, b.identity, "Target"), "Identity Target");
    b.obstacle = must(srm_track_value(r, b.identity, "Obstacle"), "Identity Obstacle");
    if (srm_n_track_attrs(r) != 4) {
        fprintf(stderr, "error: this controller knows 4 track attributes\n");
        exit(1);
    }
    return b;
}

/* One control step: the percept in, the action out (here: printed), and
 * with a recording, the decision and its percept as a line of it. */
static void step(srm_robot *r, const struct bindings *b, FILE *recording, uint64_t k, int stall,
                 int in_gripper, const struct sighting *seen, int n_seen) {
    srm_set_sensor(r, b->stall, stall);
    srm_set_sensor(r, b->in_gripper, in_gripper);
    srm_set_sensor(r, b->n_tracks, n_seen);
    srm_clear_tracks(r);
    for (int i = 0; i < n_seen; i++) {
        double track[4];
        track[b->range] = seen[i].range;
        track[b->bearing] = seen[i].bearing;
        track[b->orientation] = 0;
        track[b->identity] = seen[i].identity;
        srm_push_track(r, track, 4);
    }
    srm_sort_tracks_by(r, b->range);

    srm_decision d;
    int fired = srm_decide(r, &d) == 1;
    if (recording) {
        char line[4096]; /* room for some 40 tracks; srm_record says if it needs more */
        int64_t n = srm_record(r, 0, k, fired ? &d : NULL, line, sizeof line);
        if (n >= 0 && (uint64_t)n < sizeof line)
            fputs(line, recording);
    }
    if (!fired) {
        printf("no rule matches: stand still\n");
        return;
    }
    printf("%s: %s", srm_rule_name(r, d.rule), srm_action_name(r, d.action));
    for (int32_t p = 0; p < d.n_params; p++)
        printf("%s%s = %g", p ? ", " : " (", srm_param_name(r, d.action, p), d.params[p]);
    if (d.n_params)
        printf(")");
    /* The track that made the rule match: the one to steer to or away from. */
    if (d.witness >= 0)
        printf(", by the track %g m away at %g deg", srm_track(r, d.witness, b->range),
               srm_track(r, d.witness, b->bearing));
    printf("\n");
}

int main(int argc, char **argv) {
    if (argc != N_ARGS + 1 && argc != N_ARGS + 2) {
        fprintf(stderr, "usage: %s " USAGE "\n", argv[0]);
        return 2;
    }
    char error[512];
    srm_robot *r = open_rules(argv, error, sizeof error);
    if (!r) {
        fprintf(stderr, "error: %s\n", error);
        return 1;
    }
    struct bindings b = bind(r);
    const char *recording_path = argc == N_ARGS + 2 ? argv[N_ARGS + 1] : NULL;
    FILE *recording = recording_path ? fopen(recording_path, "w") : NULL;
    if (recording_path && !recording) {
        perror(recording_path);
        return 1;
    }
    printf("%d rules\n", srm_n_rules(r));

    struct sighting far[] = {{3.5, 10, b.obstacle}, {2.0, -20, b.target}};
    step(r, &b, recording, 0, 0, 0, far, 2);
    struct sighting near[] = {{0.9, 25, b.robot}, {0.5, -5, b.target}};
    step(r, &b, recording, 1, 0, 0, near, 2);
    step(r, &b, recording, 2, 0, 1, NULL, 0);

    srm_robot_free(r);
    if (recording && fclose(recording) != 0) {
        perror(recording_path);
        return 1;
    }
    return 0;
}
