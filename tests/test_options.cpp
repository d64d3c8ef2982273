// The methods' option table (pipeline/option_table.hpp): every row is taken by some method and
// sets what it names; a method refuses the others; text round-trips exactly; docs/options.md
// holds the table as the library writes it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "pipeline/option_names.hpp"
#include "pipeline/option_table.hpp"

using namespace stinr;
using namespace stinr::pipeline;

TEST_CASE("every option has one row, is taken by some method and sets a field of that method only") {
  std::set<std::string> names;
  for (const OptionSpec& s : option_table()) {
    CAPTURE(s.name);
    CHECK(names.insert(s.name).second);
    CHECK(!option_methods(s).empty());
    CHECK(find_option(s.name) == &s);
    for (const std::string& m : methods()) {
      Options o;
      o.method = m;
      if (!option_applies(s, m)) {
        CHECK_THROWS_AS(set_option_text(o, s.name, "1"), SettingError);
        continue;
      }
      // Each method's field starts absent, and setting it makes given_options list it.
      CHECK(given_options(o).empty());
      const std::string text = option_type(s) == 3 ? "x" : option_type(s) == 4 ? "on" : "3";
      set_option_text(o, s.name, text);
      const auto given = given_options(o);
      REQUIRE(given.size() == 1);
      CHECK(given[0].first == s.name);
    }
  }
  CHECK(find_option("lambda_") == find_option("lambda"));
  CHECK(find_option("no_such_option") == nullptr);
}

TEST_CASE("the refusal names who takes an option") {
  CHECK(option_takers(*find_option("tv")) == "fista, fista-avg, fista-st, admm and inr");
  CHECK(option_takers(*find_option("lr_object")) == "--method inr");
  CHECK(option_takers(*find_option("seed")) == "--method udn and inr");
  CHECK(option_takers(*find_option("window")) == "fista, fista-avg, fista-st, admm, wiener and inr (udn fits each frame on its own)");
  Options o;
  o.method = "wiener";
  CHECK_THROWS_WITH_AS(set_option_text(o, "tv", "1e-3"), doctest::Contains("applies to fista, fista-avg, fista-st, admm and inr only"),
                       SettingError);
  CHECK_THROWS_WITH_AS(set_option_text(o, "lambda", "abc"), doctest::Contains("expected a number"), SettingError);
  CHECK_THROWS_WITH_AS(set_option_text(o, "what", "1"), doctest::Contains("no such option"), SettingError);
}

namespace {
// A value of the row's type (int, float, double or unsigned) from a double.
OptionValue value_of(const OptionSpec& s, double v) {
  switch (option_type(s)) {
    case 0: return int(v);
    case 1: return float(v);
    case 2: return v;
    default: return uint64_t(v);
  }
}
}  // namespace

TEST_CASE("every number's range is in its row, and check_options holds each method's values to it") {
  // For each row with a range and each method that takes it: a value just outside is refused by
  // check_options, naming the option and the range; the value at a closed end is taken.
  size_t ranged = 0;
  for (const OptionSpec& s : option_table()) {
    if (!s.range) continue;
    ++ranged;
    const std::string name = s.name;
    CAPTURE(name);
    CHECK(option_doc(s).find("; range " + s.range->str()) != std::string::npos);
    CHECK(options_markdown().find("; range " + s.range->str()) != std::string::npos);
    const bool integral = option_type(s) == 0 || option_type(s) == 5;
    const double bad = s.range->lo_open ? s.range->lo : s.range->lo - (integral ? 1 : 1e-3 * std::max(1.0, std::abs(s.range->lo)));
    for (const std::string& m : option_methods(s)) {
      CAPTURE(m);
      // (an unsigned row cannot hold a value below 0: its text "-1" is refused by the parser)
      if (!(option_type(s) == 5 && bad < 0)) {
        Options o;
        o.method = m;
        set_option(o, s, value_of(s, bad));
        CHECK_THROWS_WITH_AS(check_options(o, 1000), doctest::Contains((name + " ").c_str()), SettingError);
        CHECK_THROWS_WITH_AS(check_options(o, 1000), doctest::Contains(s.range->str().c_str()), SettingError);
      }
      if (!s.range->hi_open && s.range->hi < 1e6) {
        Options top;
        top.method = m;
        set_option(top, s, value_of(s, s.range->hi));
        CHECK_NOTHROW(check_options(top, 1000));
      }
    }
  }
  CHECK(ranged >= 25);
}

TEST_CASE("given options round-trip through their text exactly") {
  Options o;
  o.method = "inr";
  o.inr.lr_object = 1.f / 3.f;
  o.inr.holdout = 0.1;
  o.inr.motion = false;
  o.inr.seed = 18446744073709551615ull;
  o.inr.preset = "small";
  o.inr.iters = 7;
  Options back;
  back.method = "inr";
  for (const auto& [name, text] : given_options(o)) set_option_text(back, name, text);
  CHECK(*back.inr.lr_object == *o.inr.lr_object);
  CHECK(*back.inr.holdout == *o.inr.holdout);
  CHECK(*back.inr.motion == false);
  CHECK(*back.inr.seed == *o.inr.seed);
  CHECK(*back.inr.preset == "small");
  CHECK(*back.inr.iters == 7);
  CHECK(given_options(back) == given_options(o));
  CHECK_THROWS_AS(set_option_text(back, "iters", "99999999999"), SettingError);
  CHECK_THROWS_AS(set_option_text(back, "seed", "-1"), SettingError);
}

TEST_CASE("bench scenes' --set takes the INR's rows") {
  InrOptions i;
  set_inr_option(i, "lr_motion", "0.002");
  CHECK(*i.lr_motion == doctest::Approx(0.002));
  CHECK_THROWS_WITH_AS(set_inr_option(i, "mu1", "1"), doctest::Contains("is not an INR option"), SettingError);
}

TEST_CASE("docs/options.md holds the option table as the library writes it") {
  std::ifstream f(std::string(STINR_SOURCE_DIR) + "/docs/options.md");
  REQUIRE(f);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- the table: options_markdown() -->\n", end = "<!-- end of the table -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  const std::string table = doc.substr(a + begin.size(), b - a - begin.size());
  if (table != options_markdown()) {
    std::ofstream out(std::string(STINR_TEST_TMP) + "/options_table.md");
    out << options_markdown();
    FAIL("docs/options.md's table differs from options_markdown(); the library's is in " STINR_TEST_TMP "/options_table.md");
  }
}
