/*
 * Replays a script of control steps through srm.hpp, as replay.c does
 * through C (the script's format is described there), for tests/foreign.rs
 * to compare with the Rust engine. Usage: replay RULES.srmb SEED < SCRIPT
 */
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "srm.hpp"

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s RULES.srmb SEED < SCRIPT\n", argv[0]);
        return 2;
    }
    srm::Robot robot(argv[1], std::stoull(argv[2]));
    // Moved twice, so that the move operations are what runs.
    srm::Robot moved = std::move(robot);
    robot = std::move(moved);
    std::string line;
    std::optional<srm::Decision> last;
    while (std::getline(std::cin, line)) {
        std::istringstream words(line.substr(1));
        std::vector<double> values;
        std::string word;
        while (words >> word)
            values.push_back(std::stod(word));
        try {
            switch (line[0]) {
            case 's':
                robot.set_sensor(static_cast<int32_t>(values.at(0)), values.at(1));
                break;
            case 'c':
                robot.clear_tracks();
                break;
            case 't':
                robot.push_track(values.data(), values.size());
                break;
            case 'o':
                robot.sort_tracks_by(static_cast<int32_t>(values.at(0)));
                break;
            case 'w':
                robot.set_strengths(values.data(), values.size());
                break;
            case 'd': {
                last = robot.decide();
                if (auto d = last) {
                    std::printf("%d %d %d", d->rule, d->action, d->witness.value_or(-1));
                    for (int32_t p = 0; p < d->n_params; p++)
                        std::printf(" %.17g", d->params[p]);
                } else {
                    std::printf("none");
                }
                std::printf(" |");
                for (int32_t r = 0; r < robot.n_rules(); r++)
                    if (robot.is_active(r))
                        std::printf(" %d", r);
                std::printf("\n");
                break;
            }
            case 'r':
                std::printf("%s", robot.record(last, static_cast<uint64_t>(values.at(0)),
                                               static_cast<uint64_t>(values.at(1)))
                                      .c_str());
                break;
            default:
                std::fprintf(stderr, "error: unknown command `%c`\n", line[0]);
                return 2;
            }
        } catch (const std::invalid_argument &) {
            std::printf("refused\n");
        }
    }
    return 0;
}
