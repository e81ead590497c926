#pragma once
// TEST FIXTURE, not head data: the neutral feature points of a plausible face as a quadface.fdps
// document (cm, y up, +z forward, +x = the face's own left), for the command-line tests that hand
// `check` an FDP file. The same proportions as tests/unit/face_fixture.hpp, without its offset.
#include <nlohmann/json.hpp>

#include <string>

namespace quadface::testing {

inline nlohmann::json fixture_fdps_json() {
    nlohmann::json points = nlohmann::json::object();
    auto add = [&](const std::string& id, double x, double y, double z) { points[id] = {x, y, z}; };
    auto pair = [&](const std::string& left, const std::string& right, double x, double y,
                    double z) {
        add(left, x, y, z);
        add(right, -x, y, z);
    };
    pair("3.5", "3.6", 3.15, 0.0, 9.0);
    pair("3.1", "3.2", 3.15, 0.55, 9.3);
    pair("3.3", "3.4", 3.15, -0.55, 9.3);
    pair("4.1", "4.2", 1.2, 1.6, 9.9);
    pair("4.3", "4.4", 3.2, 2.0, 9.6);
    pair("4.5", "4.6", 5.0, 1.6, 8.6);
    pair("5.1", "5.2", 4.2, -4.0, 8.2);
    pair("5.3", "5.4", 4.6, -1.8, 8.4);
    pair("9.1", "9.2", 1.6, -4.1, 10.6);
    add("9.3", 0, -3.7, 12.0);
    add("9.15", 0, -4.4, 10.8);
    add("2.1", 0, -9.5, 9.6);
    add("2.2", 0, -6.1, 10.6);
    add("2.3", 0, -6.2, 10.5);
    pair("2.4", "2.5", 2.3, -6.15, 9.9);
    pair("2.6", "2.7", 1.15, -6.05, 10.4);
    pair("2.8", "2.9", 1.15, -6.25, 10.35);
    add("2.10", 0, -8.3, 10.2);
    add("8.1", 0, -5.5, 11.0);
    add("8.2", 0, -6.9, 10.8);
    pair("8.3", "8.4", 2.5, -6.15, 9.8);
    return {{"schema", "quadface.fdps"}, {"version", 1}, {"points", points}};
}

} // namespace quadface::testing
