// The .fis reader on real-world formatting, and write-then-read round trips.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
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
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-5000), "-5000");
  EXPECT_EQ(format_number(1e-7), "1e-07");
  for (double v : {1.0 / 3, -2.0 / 7, 6.02214076e23, 5e-324})
    EXPECT_EQ(std::strtod(format_number(v).c_str(), nullptr), v);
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

}  // namespace
}  // namespace ridelab::fuzzy
