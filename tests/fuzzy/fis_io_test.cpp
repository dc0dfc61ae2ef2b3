// The .fis reader on real-world formatting, and write-then-read round trips.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/text.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

const char* kMessy =
    "% a comment\r\n"
    "# another comment\r\n"
    "\r\n"
    "[Rules]\r\n"
    "  1 -2.2 , 1 (0.5) : 2\r\n"
    "2 0, -2.05 (1) :1\r\n"
    "[Output1]\r\n"
    "  NumMFs = 2\r\n"
    "  MF2 = 'big one'   :  'trapmf' , [ 0.5, 1, 2, 3 ]\r\n"
    "  MF1 = 'small one' : 'trimf', [-1 0 1]\r\n"
    "  Name = 'the force'\r\n"
    "  Range = [ -1 , 2 ]\r\n"
    "[System]\r\n"
    "  Type = 'mamdani'\r\n"
    "  Name = 'messy system'\r\n"
    "  NumInputs = 2\r\n"
    "  NumOutputs = 1\r\n"
    "  NumRules = 2\r\n"
    "  AndMethod = 'prod'\r\n"
    "[Input2]\r\n"
    "Name='b'\r\n"
    "Range=[0 1]\r\n"
    "NumMFs=2\r\n"
    "MF1='lo':'linzmf',[0 1]\r\n"
    "MF2='hi':'linsmf',[0 1]\r\n"
    "[Input1]\r\n"
    "Name='a b c'\r\n"
    "Range=[-1e1 +1E1]\r\n"
    "NumMFs=2\r\n"
    "MF1='n':'gaussmf',[3 -10]\r\n"
    "MF2='p':'gaussmf',[3 10]";  // no final newline

TEST(FisIo, ReadsMessyRealWorldFormatting) {
  const Fis f = parse_fis(kMessy, "messy.fis");
  EXPECT_EQ(f.name(), "messy system");
  EXPECT_EQ(f.and_method(), Op::prod);
  EXPECT_EQ(f.or_method(), Op::max);  // MATLAB default
  ASSERT_EQ(f.inputs().size(), 2u);
  EXPECT_EQ(f.inputs()[0].name, "a b c");
  EXPECT_EQ(f.inputs()[0].min, -10);
  EXPECT_EQ(f.inputs()[0].max, 10);
  EXPECT_EQ(f.inputs()[1].terms[0].shape, Shape::linzmf);
  EXPECT_EQ(f.outputs()[0].name, "the force");
  EXPECT_EQ(f.outputs()[0].terms[0].name, "small one");
  EXPECT_EQ(f.outputs()[0].terms[1].params, (std::vector<double>{0.5, 1, 2, 3}));
  ASSERT_EQ(f.rules().size(), 2u);
  const Rule& r1 = f.rules()[0];
  EXPECT_EQ(r1.antecedents[0].term, 0);
  EXPECT_EQ(r1.antecedents[1].term, 1);
  EXPECT_TRUE(r1.antecedents[1].negated);
  EXPECT_EQ(r1.antecedents[1].hedge_code, 20);  // very
  EXPECT_EQ(r1.weight, 0.5);
  EXPECT_EQ(r1.connection, Connection::or_);
  const Rule& r2 = f.rules()[1];
  EXPECT_FALSE(r2.antecedents[1].used());
  EXPECT_TRUE(r2.consequents[0].negated);
  EXPECT_EQ(r2.consequents[0].hedge_code, 5);  // somewhat
}

TEST(FisIo, ClauseNumbers) {
  const auto c = Clause::from_fis_number(-3.3);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->term, 2);
  EXPECT_TRUE(c->negated);
  EXPECT_EQ(c->hedge_code, 30);
  EXPECT_DOUBLE_EQ(c->hedge_exponent(), 3.0);
  EXPECT_EQ(Clause::from_fis_number(2.05)->hedge_code, 5);
  EXPECT_EQ(Clause::from_fis_number(1.4)->hedge_code, 40);
  EXPECT_FALSE(Clause::from_fis_number(0.5));
  EXPECT_FALSE(Clause::from_fis_number(std::nan("")));
}

TEST(FisIo, FormatNumberIsShortestRoundTrip) {
  EXPECT_EQ(shortest_number(0.1), "0.1");
  EXPECT_EQ(shortest_number(-5000), "-5000");
  EXPECT_EQ(shortest_number(1e-7), "1e-07");
  for (double v : {1.0 / 3, -2.0 / 7, 6.02214076e23, 5e-324})
    EXPECT_EQ(std::strtod(shortest_number(v).c_str(), nullptr), v);
}

void expect_round_trip(const Fis& f) {
  const std::string text = write_fis(f);
  const Fis back = parse_fis(text, "written");
  EXPECT_EQ(back, f);
  EXPECT_EQ(write_fis(back), text);
}

TEST(FisIo, WriteThenReadGivesAnIdenticalFis) {
  expect_round_trip(parse_fis(kMessy));
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("tests/golden/fis"))) {
    if (e.path().extension() != ".fis") continue;
    SCOPED_TRACE(e.path().string());
    expect_round_trip(read_fis_file(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 50u);
  expect_round_trip(read_fis_file(test::source_path("data/paper.fis")));
}

TEST(FisIo, WriteFileIsAtomic) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ridelab_fis_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "out.fis").string();
  const Fis f = read_fis_file(test::source_path("data/paper.fis"));
  write_fis_file(f, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(read_fis_file(path), f);
  std::filesystem::remove_all(dir);
}

TEST(FisIo, PaperFisIsTable1) {
  const Fis f = read_fis_file(test::source_path("data/paper.fis"));
  EXPECT_EQ(f.rules().size(), 50u);
  ASSERT_EQ(f.inputs().size(), 3u);
  EXPECT_EQ(f.inputs()[2].min, -0.1);
  EXPECT_EQ(f.outputs()[0].terms.size(), 9u);
  EXPECT_EQ(f.outputs()[0].terms[4].params, (std::vector<double>{-1250, 0, 1250}));
  for (std::size_t r = 25; r < 50; ++r) {  // Table 1, R26-R50: "A1-A2 is not ZE"
    EXPECT_TRUE(f.rules()[r].antecedents[2].negated);
    EXPECT_EQ(f.rules()[r].antecedents[2].term, 1);
  }
}

// Two inputs, two outputs; line numbers in the comments.
const std::string kTwoByTwo =
    "[System]\n"                  // 1
    "Type='mamdani'\n"            // 2
    "NumInputs=2\n"               // 3
    "NumOutputs=2\n"              // 4
    "[Input1]\n"                  // 5
    "Name='x'\n"                  // 6
    "Range=[0 1]\n"               // 7
    "NumMFs=2\n"                  // 8
    "MF1='lo':'trimf',[0 0 1]\n"  // 9
    "MF2='hi':'trimf',[0 1 1]\n"  // 10
    "[Input2]\n"                  // 11
    "Name='v'\n"                  // 12
    "Range=[0 1]\n"               // 13
    "NumMFs=1\n"                  // 14
    "MF1='lo':'trimf',[0 0 1]\n"  // 15
    "[Output1]\n"                 // 16
    "Name='y'\n"                  // 17
    "Range=[0 1]\n"               // 18
    "NumMFs=1\n"                  // 19
    "MF1='lo':'trimf',[0 0 1]\n"  // 20
    "[Output2]\n"                 // 21
    "Name='z'\n"                  // 22
    "Range=[0 1]\n"               // 23
    "NumMFs=1\n"                  // 24
    "MF1='lo':'trimf',[0 0 1]\n"  // 25
    "[Rules]\n"                   // 26
    "1 1, 1 1 (1) : 1\n";         // 27

std::string edited(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(FisIo, RepeatedNamesAreErrorsAtTheirLine) {
  EXPECT_NO_THROW(parse_fis(kTwoByTwo));
  // an input and an output may share a name, and so may terms of different variables
  EXPECT_NO_THROW(parse_fis(edited(kTwoByTwo, "Name='y'", "Name='x'")));
  struct Case {
    std::string text;
    std::size_t line;
    const char* needle;
  };
  const Case cases[] = {
      {edited(kTwoByTwo, "Name='v'", "Name='x'"), 12,
       "Input2 Name 'x' is Input1's already; variable names must differ"},
      {edited(kTwoByTwo, "Name='z'", "Name='y'"), 22,
       "Output2 Name 'y' is Output1's already; variable names must differ"},
      {edited(kTwoByTwo, "MF2='hi'", "MF2='lo'"), 10,
       "Input1 MF2: the term name 'lo' is MF1's already; term names must differ within a "
       "variable"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.needle);
    try {
      parse_fis(c.text, "dup.fis");
      ADD_FAILURE() << "accepted";
    } catch (const FisError& e) {
      EXPECT_EQ(e.file(), "dup.fis");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(e.message().find(c.needle), std::string::npos) << e.what();
    }
  }
  // MF lines out of order: the repeated name is reported on the higher-numbered term's line
  const std::string swapped = edited(
      edited(kTwoByTwo, "MF1='lo':'trimf',[0 0 1]\nMF2='hi'", "MF2='lo':'trimf',[0 1 1]\nMF1='lo'"),
      "MF1='lo':'trimf',[0 1 1]", "MF1='lo':'trimf',[0 0 1]");
  try {
    parse_fis(swapped, "dup.fis");
    ADD_FAILURE() << "accepted";
  } catch (const FisError& e) {
    EXPECT_EQ(e.line(), 9u) << e.what();
    EXPECT_NE(e.message().find("MF2: the term name 'lo' is MF1's already"), std::string::npos)
        << e.what();
  }
}

TEST(FisIo, MessagesEscapeTheFileAndShowShortNumbers) {
  try {
    parse_fis("[System]\nType='\xe9\x1b'\n", "t.fis");
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(e.message().find("unexpected control character"), std::string::npos) << e.what();
  }
  try {
    parse_fis(edited(kTwoByTwo, "Type='mamdani'", "Type='mam\xe9'"), "t.fis");
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_EQ(e.message(), "Type 'mam\\xe9' is not valid; expected mamdani or sugeno");
  }
  try {
    parse_fis(edited(kTwoByTwo, "Range=[0 1]", "Range=[0.30000000000000004 -1e300]"), "t.fis");
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_EQ(e.line(), 7u);
    EXPECT_EQ(e.message(), "Input1 Range [0.3 -1e+300] is empty or inverted: expected min < max");
  }
  try {
    parse_fis(edited(kTwoByTwo, "1 1, 1 1 (1) : 1", "1 12345678901.5, 1 1 (1) : 1"), "t.fis");
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_EQ(e.line(), 27u);
    EXPECT_NE(e.message().find("rule 1, input 2: 1.23457e+10 is not a term index"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ridelab::fuzzy
