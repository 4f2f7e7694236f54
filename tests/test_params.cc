#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/params.h"

namespace cipg {
namespace {

struct Demo {
  enum class Mode { kA, kB };
  double rate = 0.5;
  int count = 3;
  bool flag = false;
  Mode mode = Mode::kA;
  void bind(ParamList& p) {
    p.real("rate", rate, "1/s", "a rate", {0, 1});
    p.integer("count", count, "", "a count", {1, 10});
    p.boolean("flag", flag, "a flag");
    p.enumeration("mode", mode, {"a", "b"}, "a mode");
  }
};

TEST(Params, AppliesValidValues) {
  Demo d = make_params<Demo>({{"rate", "0.25"}, {"count", "7"}, {"flag", "on"}, {"mode", "b"}}, "demo");
  EXPECT_EQ(d.rate, 0.25);
  EXPECT_EQ(d.count, 7);
  EXPECT_TRUE(d.flag);
  EXPECT_EQ(d.mode, Demo::Mode::kB);
}

TEST(Params, RoundTripsThroughText) {
  Demo d;
  d.rate = 0.1 + 0.2;  // not exactly 0.3: the text must still read back bit-exactly
  const ParamMap values = param_values(d);
  Demo back = make_params<Demo>(values, "demo");
  EXPECT_EQ(back.rate, d.rate);
  EXPECT_EQ(values.at("mode"), "a");
}

TEST(Params, RejectsBadInputWithTheValidValues) {
  auto message = [](ParamMap m) {
    try {
      make_params<Demo>(m, "demo");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"speed", "1"}}).find("unknown parameter 'speed'; valid parameters: rate, count, flag, mode"),
            std::string::npos);
  EXPECT_NE(message({{"rate", "2"}}).find("'rate' = '2' is invalid; expected a finite number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(message({{"rate", "nan"}}).find("'rate' = 'nan'"), std::string::npos);
  EXPECT_NE(message({{"rate", "inf"}}).find("'rate' = 'inf'"), std::string::npos);
  EXPECT_NE(message({{"rate", "0.5x"}}).find("invalid"), std::string::npos);
  EXPECT_NE(message({{"count", "2.5"}}).find("an integer in [1, 10]"), std::string::npos);
  EXPECT_NE(message({{"flag", "maybe"}}).find("true or false"), std::string::npos);
  EXPECT_NE(message({{"mode", "c"}}).find("one of: a, b"), std::string::npos);
}

TEST(Params, ParsesDoubleListsStrictly) {
  std::vector<double> v;
  EXPECT_TRUE(parse_double_list("1,-2.5,3e-3", v));
  EXPECT_EQ(v, (std::vector<double>{1, -2.5, 3e-3}));
  EXPECT_FALSE(parse_double_list("1,,2", v));
  EXPECT_FALSE(parse_double_list("1,2,", v));
  EXPECT_FALSE(parse_double_list("1;2", v));
  EXPECT_FALSE(parse_double_list("", v));
  EXPECT_FALSE(parse_double_list("1,nan", v));
}

}  // namespace
}  // namespace cipg

namespace cipg {
namespace {
struct Seeded {
  unsigned long long seed = 1;
  void bind(ParamList& p) { p.unsigned64("seed", seed, "a seed"); }
};

// Found by fuzz_policy: the error message of a 64-bit parameter converted 2^64 to long long (UB).
TEST(Params, SixtyFourBitErrorsNameTheRange) {
  try {
    make_params<Seeded>({{"seed", "-3"}}, "demo");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("an integer in [0, 18446744073709551615]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(make_params<Seeded>({{"seed", "18446744073709551615"}}, "demo").seed, 18446744073709551615ULL);
}
}  // namespace
}  // namespace cipg
