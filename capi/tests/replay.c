/*
 * Replays a script of control steps through the C interface, for
 * tests/c_robot.rs to compare with the Rust engine. Usage: replay RULES.srmb
 * SEED < SCRIPT. A line of the script is one call:
 *
 *   s ID VALUE         srm_set_sensor
 *   c                  srm_clear_tracks
 *   t V0 V1 ...        srm_push_track (as many values as given)
 *   o ATTR             srm_sort_tracks_by
 *   w S0 S1 ...        srm_set_strengths
 *   d                  srm_decide, printing "RULE ACTION WITNESS P0 P1 ... | A0 A1 ..."
 *                      (the parameters, then the active rules), or "none | ..."
 *   r ROBOT STEP       srm_record of the last decision, printing the line
 *
 * A call that returns -1 prints "refused" and goes on.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "srm.h"

enum { MAX_VALUES = 4096 };

/* Reads the numbers after the command letter into `values`. */
static size_t numbers(char *rest, double *values) {
    size_t n = 0;
    char *end;
    for (double v = strtod(rest, &end); end != rest && n < MAX_VALUES; v = strtod(rest, &end)) {
        values[n++] = v;
        rest = end;
    }
    return n;
}

static void print_active(const srm_robot *r) {
    printf(" |");
    for (int32_t i = 0; i < srm_n_rules(r); i++)
        if (srm_is_active(r, i) == 1)
            printf(" %d", i);
    printf("\n");
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s RULES.srmb SEED < SCRIPT\n", argv[0]);
        return 2;
    }
    char error[512];
    srm_robot *r = srm_robot_open(argv[1], strtoull(argv[2], NULL, 10), error, sizeof error);
    if (!r) {
        fprintf(stderr, "error: %s\n", error);
        return 1;
    }
    static char line[1 << 16];
    static double values[MAX_VALUES];
    static char recorded[1 << 16];
    srm_decision last;
    int fired = 0;
    while (fgets(line, sizeof line, stdin)) {
        size_t n = numbers(line + 1, values);
        int status = 0;
        switch (line[0]) {
        case 's':
            status = n == 2 ? srm_set_sensor(r, (int32_t)values[0], values[1]) : -1;
            break;
        case 'c':
            srm_clear_tracks(r);
            break;
        case 't':
            status = srm_push_track(r, values, n);
            break;
        case 'o':
            status = n == 1 ? srm_sort_tracks_by(r, (int32_t)values[0]) : -1;
            break;
        case 'w':
            status = srm_set_strengths(r, values, n);
            break;
        case 'd': {
            srm_decision d;
            fired = srm_decide(r, &d) == 1;
            if (fired) {
                printf("%d %d %d", d.rule, d.action, d.witness);
                for (int32_t p = 0; p < d.n_params; p++)
                    printf(" %.17g", d.params[p]);
                last = d;
            } else {
                printf("none");
            }
            print_active(r);
            break;
        }
        case 'r': {
            int64_t len = n == 2 ? srm_record(r, (uint64_t)values[0], (uint64_t)values[1],
                                              fired ? &last : NULL, recorded, sizeof recorded)
                                 : -1;
            if (len < 0 || (uint64_t)len >= sizeof recorded)
                status = -1;
            else
                fputs(recorded, stdout);
            break;
        }
        default:
            fprintf(stderr, "error: unknown command `%c`\n", line[0]);
            return 2;
        }
        if (status != 0)
            printf("refused\n");
    }
    srm_robot_free(r);
    return 0;
}
