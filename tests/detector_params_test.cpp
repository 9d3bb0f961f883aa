// The one detector-parameter parser (detector_params.hpp): its rules, and that geometric and
// fcnn both go through them.
#include <gtest/gtest.h>

#include <cstdint>
#include <lb/detectors/detector_params.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/geometric.hpp>
#include <stdexcept>
#include <string>

namespace {

enum class Colour { kRed, kGreen, kBlue };

struct Config {
  double range_m = 50.0;
  int cells = 3;
  bool on = false;
  std::uint64_t seed = 7;
  std::string file = "x";
  Colour colour = Colour::kRed;
};

std::vector<lb::ParamSpec> table(Config& c) {
  return {{"range_m", &c.range_m, 0.5, 100},
          {"cells", &c.cells, 1, 50},
          {"on", &c.on},
          {"seed", &c.seed},
          {"file", &c.file},
          lb::param_choice(
              "colour", &c.colour,
              {{"red", Colour::kRed}, {"green", Colour::kGreen}, {"blue", Colour::kBlue}})};
}

// The std::invalid_argument `parse` throws for `params`, or "" when it accepts them.
template <class Parse>
std::string error_from(Parse parse, const lb::DetectorParams& params) {
  try {
    parse(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string error_of(const lb::DetectorParams& params) {
  return error_from(
      [](const lb::DetectorParams& p) {
        Config c;
        lb::apply_params(table(c), p);
      },
      params);
}

TEST(DetectorParams, FillsEachFieldAndKeepsTheDefaults) {
  Config c;
  lb::apply_params(table(c), {{"range_m", "2.5"}, {"on", "yes"}, {"colour", "blue"}});
  EXPECT_EQ(c.range_m, 2.5);
  EXPECT_TRUE(c.on);
  EXPECT_EQ(c.colour, Colour::kBlue);
  EXPECT_EQ(c.cells, 3);  // not given: the default
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.file, "x");
  lb::apply_params(table(c), {{"cells", "50"}, {"seed", "18446744073709551615"}, {"file", ""}});
  EXPECT_EQ(c.cells, 50);
  EXPECT_EQ(c.seed, 18446744073709551615u);
  EXPECT_EQ(c.file, "");
  lb::apply_params(table(c), {});  // nothing given: nothing changes
  EXPECT_EQ(c.cells, 50);
}

TEST(DetectorParams, OneSetOfRules) {
  EXPECT_EQ(error_of({{"range_m", "nan"}}), "range_m: 'nan' is not a number");
  EXPECT_EQ(error_of({{"range_m", "inf"}}), "range_m: 'inf' is not a number");
  EXPECT_EQ(error_of({{"range_m", "3m"}}), "range_m: '3m' is not a number");
  EXPECT_EQ(error_of({{"range_m", ""}}), "range_m: '' is not a number");
  EXPECT_EQ(error_of({{"range_m", " 3"}}), "range_m: ' 3' is not a number");
  EXPECT_EQ(error_of({{"range_m", "0.4"}}), "range_m: 0.4 outside [0.5, 100]");
  EXPECT_EQ(error_of({{"cells", "2.5"}}), "cells: '2.5' is not an integer");
  EXPECT_EQ(error_of({{"cells", "1e300"}}), "cells: 1e300 outside [1, 50]");
  EXPECT_EQ(error_of({{"seed", "-1"}}), "seed: '-1' is not a non-negative integer");
  EXPECT_EQ(error_of({{"seed", "99999999999999999999"}}),
            "seed: '99999999999999999999' is too large");
  EXPECT_EQ(error_of({{"on", "maybe"}}), "on: 'maybe' is not true or false");
  EXPECT_EQ(error_of({{"colour", "Red"}}), "colour: 'Red' is not red, green or blue");
  EXPECT_EQ(error_of({{"size", "1"}}), "size: unknown parameter");
  for (const char* t : {"true", "True", "yes", "on", "1"})
    EXPECT_EQ(error_of({{"on", t}}), "") << t;
  for (const char* f : {"false", "False", "no", "off", "0"}) EXPECT_EQ(error_of({{"on", f}}), "");
}

TEST(DetectorParams, KeysInTableOrder) {
  Config c;
  EXPECT_EQ(lb::param_keys(table(c)),
            (std::vector<std::string>{"range_m", "cells", "on", "seed", "file", "colour"}));
}

// geometric and fcnn answer the same text the same way: both reject a non-finite number and
// accept the same boolean words (fcnn took only true/false before the shared parser).
TEST(DetectorParams, GeometricAndFcnnShareTheRules) {
  const auto fcnn_error = [](lb::DetectorParams p) {
    p.emplace("model", "m.onnx");
    return error_from(lb::parse_fcnn_params, p);
  };
  const auto geometric_error = [](const lb::DetectorParams& p) {
    return error_from([](const lb::DetectorParams& q) { lb::parse_geometric_params(q, false); }, p);
  };
  EXPECT_EQ(fcnn_error({{"range_m", "nan"}}), "range_m: 'nan' is not a number");
  EXPECT_EQ(geometric_error({{"grid_range_m", "nan"}}), "grid_range_m: 'nan' is not a number");
  EXPECT_EQ(fcnn_error({{"use_all_grids", "yes"}}), "");
  EXPECT_EQ(geometric_error({{"tracking", "yes"}}), "");
  EXPECT_EQ(fcnn_error({{"use_all_grids", "si"}}), "use_all_grids: 'si' is not true or false");
  EXPECT_EQ(geometric_error({{"tracking", "si"}}), "tracking: 'si' is not true or false");
  EXPECT_TRUE(
      lb::parse_fcnn_params({{"model", "m.onnx"}, {"use_all_grids", "on"}}).cluster.use_all_grids);
  EXPECT_EQ(fcnn_error({{"colour", "red"}}), "colour: unknown fcnn parameter");
  EXPECT_EQ(geometric_error({{"colour", "red"}}), "colour: unknown parameter");
}

}  // namespace
