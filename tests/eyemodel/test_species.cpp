// Species files and border tables: parsing, validation, clear errors.
#include <gtest/gtest.h>

#include <cmath>

#include "beeview/eyemodel/species.h"
#include "beeview/core/input_error.h"
#include "species_builder.h"
#include "test_util.h"

using namespace beeview;
using namespace beeview::eye;

namespace {
// Runs f, expects an InputError and returns it.
template <class F>
InputError error_of(F&& f) {
  return beeview::test::input_error_of(std::forward<F>(f));
}
}  // namespace

TEST(Species, BuiltInHoneybeeHasStuerzlConstants) {
  const Species& s = honeybee();
  EXPECT_EQ(s.angles.h_min_deg, 2.4);
  EXPECT_EQ(s.angles.h_mid_deg, 3.7);
  EXPECT_EQ(s.angles.h_max_deg, 4.6);
  EXPECT_EQ(s.angles.v_min_deg, 1.5);
  EXPECT_EQ(s.angles.v_max_deg, 4.5);
  EXPECT_EQ(s.pole_guard_deg, 88.9);
  EXPECT_EQ(s.acceptance_deg, 2.6);
  EXPECT_EQ(s.lateral.points.size(), 17u);
  EXPECT_EQ(s.frontal.points.size(), 17u);
  EXPECT_EQ(s.lateral_outside_deg, 300.0);
  EXPECT_EQ(s.frontal_outside_deg, -200.0);
}

// The shipped species file, the built-in copy and Seidl's table agree exactly.
TEST(Species, ShippedFileBuiltInAndSeidlTableAgree) {
  const Species file = load_species_file(test::data_path("data/species/honeybee.json"));
  const BorderTables csv = load_border_csv(test::data_path("data/borders/seidl1981_honeybee.csv"));
  const Species& bee = honeybee();
  for (const auto& [a, b, c] : {std::tuple{&file.lateral, &bee.lateral, &csv.lateral},
                                std::tuple{&file.frontal, &bee.frontal, &csv.frontal}}) {
    ASSERT_EQ(a->points.size(), c->points.size());
    for (std::size_t i = 0; i < a->points.size(); ++i) {
      EXPECT_EQ(a->points[i].elevation_deg, c->points[i].elevation_deg);
      EXPECT_EQ(a->points[i].azimuth_deg, c->points[i].azimuth_deg);
      EXPECT_EQ(b->points[i].azimuth_deg, c->points[i].azimuth_deg);
    }
  }
  EXPECT_EQ(csv.lateral.points[8].azimuth_deg, 156.7);  // e = 0
  EXPECT_EQ(csv.frontal.points[8].azimuth_deg, -14.5);
}

TEST(Species, NaNLiteralIsAJsonErrorWithLine) {
  const std::string text = "{\n  \"name\": \"x\",\n  \"pole_guard_deg\": NaN\n}\n";
  const InputError e = error_of([&] { parse_species_json(text, "bad.json"); });
  EXPECT_EQ(e.file(), "bad.json");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos);
}

TEST(Species, InfiniteNumberNamesFieldOrLine) {
  const std::string text =
      "{\"name\": \"x\", \"pole_guard_deg\": 80, \"acceptance_deg\": 2,\n"
      " \"interommatidial_deg\": {\"h_min\": 1, \"h_mid\": 2,\n"
      "   \"h_max\": 1e999, \"v_min\": 1, \"v_max\": 2},\n"
      " \"border\": {\"lateral\": [[0, 100], [10, 100]], \"frontal\": [[0, -10], [10, -10]]}}\n";
  const InputError e = error_of([&] { parse_species_json(text, "inf.json"); });
  // nlohmann rejects 1e999 itself (line 3), or we reject the infinity (field).
  EXPECT_EQ(e.file(), "inf.json");
  EXPECT_TRUE(e.field() == "interommatidial_deg.h_max" || e.line() == 3) << e.what();
}

TEST(Species, MissingAndMistypedFieldsAreNamed) {
  const InputError missing = error_of([] {
    parse_species_json(R"({"name": "x", "interommatidial_deg": {"h_min": 1, "h_mid": 2,
      "h_max": 3, "v_min": 1}, "pole_guard_deg": 80, "acceptance_deg": 2})",
                       "m.json");
  });
  EXPECT_EQ(missing.field(), "interommatidial_deg.v_max");
  EXPECT_NE(std::string(missing.what()).find("missing"), std::string::npos);

  std::string text = test::species_json(honeybee().angles);
  const auto pos = text.find("\"pole_guard_deg\": ");
  text.replace(pos, text.find(',', pos) - pos, "\"pole_guard_deg\": \"high\"");
  EXPECT_EQ(error_of([&] { parse_species_json(text, "t.json"); }).field(), "pole_guard_deg");
}

TEST(Species, OutOfRangeValuesAreRejected) {
  InterommatidialAngles g = honeybee().angles;
  g.v_min_deg = 0;
  EXPECT_EQ(error_of([&] { parse_species_json(test::species_json(g), "v.json"); }).field(),
            "interommatidial_deg.v_min");
  g = honeybee().angles;
  g.h_mid_deg = -1;
  EXPECT_EQ(error_of([&] { parse_species_json(test::species_json(g), "h.json"); }).field(),
            "interommatidial_deg.h_mid");
  const InputError pole =
      error_of([&] { parse_species_json(test::species_json(honeybee().angles, 90.5), "p.json"); });
  EXPECT_EQ(pole.field(), "pole_guard_deg");
  EXPECT_NE(std::string(pole.what()).find("[0, 90]"), std::string::npos);
}

TEST(Species, BorderNeedsTwoPointsInRange) {
  const std::vector<BorderPoint> one = {{0, 150}};
  EXPECT_EQ(error_of([&] {
              parse_species_json(test::species_json(honeybee().angles, 88.9, &one), "b.json");
            }).field(),
            "border.lateral");
  const std::vector<BorderPoint> high = {{0, 150}, {95, 150}};
  EXPECT_EQ(error_of([&] {
              parse_species_json(test::species_json(honeybee().angles, 88.9, &high), "b.json");
            }).field(),
            "border.lateral[1].elevation_deg");
}

TEST(BorderCsv, ErrorsNameLineAndColumn) {
  const std::string header = "elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4\n";
  const InputError bad = error_of([&] {
    parse_border_csv(header + "0,150,0,-14\n10,abc,10,-15\n", "t.csv");
  });
  EXPECT_EQ(bad.line(), 3);
  EXPECT_EQ(bad.field(), "azimuth_max_1_2");
  EXPECT_EQ(std::string(bad.what()), "t.csv:3: azimuth_max_1_2: not a finite number: 'abc'");

  EXPECT_EQ(error_of([&] { parse_border_csv("e,a,e,a\n", "h.csv"); }).field(), "header");
  EXPECT_EQ(error_of([&] { parse_border_csv(header + "0,150,0\n", "s.csv"); }).line(), 2);
  EXPECT_EQ(error_of([&] { parse_border_csv(header + "0,150,0,nan\n", "n.csv"); }).field(),
            "azimuth_max_3_4");
  EXPECT_EQ(error_of([&] { parse_border_csv("", "e.csv"); }).field(), "header");
  // Halves may have different lengths: an empty pair is allowed.
  const BorderTables t = parse_border_csv(header + "-10,150,-10,-20\n10,160,,\n20,170,20,-25\n", "ok.csv");
  EXPECT_EQ(t.lateral.points.size(), 3u);
  EXPECT_EQ(t.frontal.points.size(), 2u);
}

TEST(Species, HoneybeeHasPeitschReceptors) {
  const Species& s = honeybee();
  ASSERT_EQ(s.receptors.size(), 3u);
  EXPECT_EQ(s.receptors[0].name, "uv");
  EXPECT_EQ(*s.receptors[0].lambda_max_nm, 344.0);
  EXPECT_EQ(s.receptors[1].name, "blue");
  EXPECT_EQ(*s.receptors[1].lambda_max_nm, 436.0);
  EXPECT_EQ(s.receptors[2].name, "green");
  EXPECT_EQ(*s.receptors[2].lambda_max_nm, 544.0);
  EXPECT_NE(s.receptors_source.find("Peitsch"), std::string::npos);
}

TEST(Species, ReceptorErrorsNameTheLineAndField) {
  auto species_with = [](const std::string& receptors) {
    std::string text = beeview::test::read_text(beeview::test::data_path("data/species/honeybee.json"));
    const auto b = text.find("\"receptors\": ["), e = text.find("],", b);
    return text.substr(0, b) + "\"receptors\": [\n" + receptors + "\n" + text.substr(e);
  };
  struct Case {
    const char* receptors;
    const char* field;
    const char* message_part;
  } cases[] = {
      {R"({"name": "uv", "lambda_max_nm": 200})", "receptors[0].lambda_max_nm", "[300, 700]"},
      {R"({"name": "uv"})", "receptors[0].name", "neither"},
      {R"({"name": "uv", "lambda_max_nm": 344, "sensitivity": "uv.csv"})", "receptors[0].name", "both"},
      {R"({"name": "UV", "lambda_max_nm": 344})", "receptors[0].name", "lower-case"},
      {R"({"name": "uv", "lambda_max_nm": 344}, {"name": "uv", "lambda_max_nm": 436})", "receptors[1].name", "already"},
      {R"({"name": "uv", "lambda_max_nm": 344, "template": "stavenga"})", "receptors[0].template", "unknown template"},
      {R"({"name": "uv", "lambda_max_nm": 344, "peak": 3})", "receptors[0].peak", "unknown key"},
  };
  for (const Case& c : cases) {
    const InputError e = error_of([&] { parse_species_json(species_with(c.receptors), "dir/bee.json"); });
    EXPECT_EQ(e.file(), "dir/bee.json") << c.receptors;
    EXPECT_EQ(e.field(), c.field) << c.receptors;
    EXPECT_GT(e.line(), 1) << c.receptors;
    EXPECT_NE(e.reason().find(c.message_part), std::string::npos) << c.receptors << ": " << e.what();
  }
  // A table is found beside the species file.
  const Species t = parse_species_json(species_with(R"({"name": "uv", "sensitivity": "uv.csv"})"), "dir/bee.json");
  EXPECT_EQ(*t.receptors[0].table_csv, "dir/uv.csv");
}
