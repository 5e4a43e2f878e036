// What the viewer's panels accept is what a scenario file accepts (issue 28):
// every number typed goes through the spec grammar (core/numbers.hpp), and
// every value the state takes exports to a file that reads back as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

// Every spelling the spec grammar reads, and its value.
const char* const kAccepted[] = {"1e-3", "-0",   "+2",      "1E13", "1e+2",  ".5",
                                 "5.",   "  7 ", "-2.5E-7", "0012", "1e-320"};
// Spellings that are not one finite number; ImGui's own double fields kept
// or cut several of them ("1e-3" lost its e, "1.2.3" read as 1.2).
const char* const kRefused[] = {"1-3", "-",   "+",     "1.2.3", "1e",  "e5", "",
                                "inf", "nan", "1e400", "0x10",  "1,5", "2 3"};

struct FormCase {
    std::string name;
    std::vector<double> values;
    std::vector<std::string> names;
};

std::vector<FormCase> every_form() {
    ViewerState state;
    std::vector<FormCase> forms;
    for (Representation r :
         {Representation::Quaternion, Representation::Matrix, Representation::Look})
        forms.push_back({std::string(representation_name(r)),
                         key_form_values(state.key_forms_of(0), r), form_field_names(r)});
    const auto& o = state.scenario().observer;
    forms.push_back({"observer",
                     {o.eye.x, o.eye.y, o.eye.z, o.coi.x, o.coi.y, o.coi.z, o.up.x, o.up.y, o.up.z},
                     observer_field_names()});
    return forms;
}

TEST(NumberFields, EveryAcceptedSpellingReadsAsTheSpecGrammarsValueInEveryField) {
    for (const FormCase& form : every_form()) {
        ASSERT_EQ(form.names.size(), form.values.size()) << form.name;
        for (std::size_t field = 0; field < form.values.size(); ++field)
            for (const char* typed : kAccepted) {
                FormDraft d;
                d.follow(form.values);
                d.type(field, typed);
                const auto read = d.read(form.names);
                ASSERT_TRUE(read) << form.name << " " << form.names[field] << " '" << typed
                                  << "': " << read.error().message;
                const double want = *parse_number(typed);
                EXPECT_EQ(std::memcmp(&(*read)[field], &want, sizeof want), 0)
                    << form.names[field] << " '" << typed << "' read as " << (*read)[field];
                // The fields not typed into keep their full-precision numbers.
                for (std::size_t other = 0; other < form.values.size(); ++other) {
                    if (other == field) continue;
                    EXPECT_EQ((*read)[other], form.values[other]);
                }
            }
    }
}

TEST(NumberFields, EveryRefusedSpellingIsRefusedNamingTheField) {
    for (const FormCase& form : every_form())
        for (std::size_t field = 0; field < form.values.size(); ++field)
            for (const char* typed : kRefused) {
                FormDraft d;
                d.follow(form.values);
                d.type(field, typed);
                const auto read = d.read(form.names);
                ASSERT_FALSE(read) << form.names[field] << " '" << typed << "' was read";
                EXPECT_EQ(read.error().message,
                          form.names[field] + ": " + parse_number(typed).error().message);
            }
}

TEST(NumberFields, AQuaternionComponentTyped1eMinus3IsATinyTurnNotARightAngle) {
    // The defect: "1e-3" became "1-3" and read as 1, a 90-degree turn.
    ViewerState state;
    state.set_editor_representation(0, Representation::Quaternion);
    FormDraft d;
    d.follow({1, 0, 0, 0});
    d.type(1, "1e-3");
    const auto values = d.read(form_field_names(Representation::Quaternion));
    ASSERT_TRUE(values);
    ASSERT_TRUE(state.set_key(0, key_from_form(Representation::Quaternion, *values)));
    EXPECT_NEAR(Degrees(state.key(0).axis_angle().angle).value, 2 * std::atan(1e-3) * 180 / M_PI,
                1e-9);
}

TEST(NumberFields, AKeyTimeIsReadByTheSpecGrammar) {
    ViewerState state;
    ASSERT_TRUE(state.set_key(0, key_from_spec("fixed:xyz:0,0,0")));
    ASSERT_TRUE(state.add_key_at_t());  // three keys: 0, 0.5, 1
    ASSERT_EQ(state.key_count(), 3);
    ASSERT_TRUE(state.set_key_time_text(1, "2.5e-1"));
    EXPECT_EQ(state.key_time(1), 0.25);
    for (const char* typed : {"1-3", "0.3.4", "-", ""}) {
        EXPECT_FALSE(state.set_key_time_text(1, typed)) << typed;
        EXPECT_EQ(state.message().text, "K1 time: " + parse_number(typed).error().message);
        EXPECT_EQ(state.key_time(1), 0.25);
    }
}

TEST(ObserverEdit, AnEyeBeyondTheScenarioLimitIsRefusedWithTheScenarioWords) {
    // The defect: 1e13 was taken, the viewports went blank, and the export
    // was refused by `attitude shot` ("$.observer.eye[0]: 1e+13 is out of range").
    ViewerState state;
    const auto before = state.scenario().observer;
    const auto r = state.set_observer({1e13, 0, 0}, {0, 0, 0}, {0, 1, 0});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message,
              "observer: EYE: 1e+13 is out of range (at most 1e+12 in magnitude)");
    EXPECT_EQ(state.scenario().observer, before);
    EXPECT_FALSE(state.set_observer({0, 0, 5}, {0, -2e12, 0}, {0, 1, 0}));
    // The limit itself is taken, and its export reads back.
    ASSERT_TRUE(state.set_observer({1e12, 0, 0}, {0, 0, 0}, {0, 1, 0}));
    const auto back = parse_scenario(state.exported_json(), "exported", "");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->observer.eye.x, 1e12);
}

// Random edits through the state's setters, with strange values they take
// (huge, tiny, negative zero, at the limits): whatever the state took, its
// export is a scenario file that parses back to the same scenario.
TEST(ViewerStateProperty, WhateverTheStateTakesExportsAndReadsBackTheSame) {
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<double> unit(-1, 1);
    const double strange[] = {0.0,   -0.0, 1e-300, -1e-300,    1e12,
                              -1e12, 0.1,  1e-7,   123456.789, 5e-324};
    const auto any = [&]() {
        return rng() % 3 == 0 ? strange[rng() % std::size(strange)]
                              : unit(rng) * std::pow(10.0, double(rng() % 13) - 6);
    };
    const char* const specs[] = {"fixed:xyz:0,90,0",
                                 "euler:zxz:10,20,30",
                                 "quat:1,1e-300,0,0",
                                 "look:3,-4,5",
                                 "axis:0,0,1:1e9",
                                 "exp:1e-300,0,0",
                                 "matrix:0,-1,0,1,0,0,0,0,1",
                                 "fixed:zyx:-0,-0,-0"};
    int taken = 0;
    for (int round = 0; round < 40; ++round) {
        ViewerState state;
        for (int edit = 0; edit < 30; ++edit) {
            switch (rng() % 9) {
                case 0:
                    taken += state
                                 .set_observer({any(), any(), any()}, {any(), any(), any()},
                                               {any(), any(), any()})
                                 .ok();
                    break;
                case 1:
                    taken +=
                        state
                            .set_key(int(rng() % 2), key_from_spec(specs[rng() % std::size(specs)]))
                            .ok();
                    break;
                case 2:
                    state.orbit(any() * 1e3, any() * 1e3, 1 + int(rng() % 4000),
                                1 + int(rng() % 4000));
                    break;
                case 3:
                    state.pan(any() * 1e3, any() * 1e3, 1 + int(rng() % 4000),
                              1 + int(rng() % 4000));
                    break;
                case 4:
                    state.zoom(any() * 100);
                    break;
                case 5:
                    state.set_order(AxisOrder::all()[rng() % AxisOrder::all().size()]);
                    break;
                case 6:
                    state.set_long_way(rng() % 2);
                    break;
                case 7:
                    state.playback().set_t(std::fabs(unit(rng)));
                    break;
                case 8:
                    (void)state.set_method_enabled(kAllMethods[rng() % kAllMethods.size()],
                                                   rng() % 2);
                    break;
            }
            const Scenario exported = state.exported_scenario();
            const auto back = parse_scenario(state.exported_json(), "exported", "");
            ASSERT_TRUE(back) << "round " << round << " edit " << edit << ": "
                              << back.error().message;
            ASSERT_EQ(*back, exported) << "round " << round << " edit " << edit;
        }
    }
    EXPECT_GT(taken, 100) << "the strange values were all refused: the test tried nothing";
}

}  // namespace
}  // namespace attitude::viewer
