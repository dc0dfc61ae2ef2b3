// `ridelab reproduce` and `ridelab simulate` end to end, as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;
using ridelab::test::run;

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      r.push_back(cell);
    rows.push_back(r);
  }
  return rows;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Reproduce, WritesEveryFileAndTheTablesAgree) {
  const fs::path root = fresh_dir("ridelab_reproduce");
  const fs::path out = root / "paper";
  const auto r = run("reproduce --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"table2.csv", "table3.csv", "paper_comparison.csv", "metrics.json",
                        "traces/passive.csv", "traces/fuzzy.csv", "traces/pid.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(r.out.find("Table 2"), std::string::npos);
  EXPECT_NE(r.out.find("Why they differ"), std::string::npos);
  EXPECT_NE(r.out.find("k2|W|/m2 = 75 m/s^2"), std::string::npos);

  // Table 2 as numbers
  const auto t2 = csv(out / "table2.csv");
  ASSERT_EQ(t2[0], (std::vector<std::string>{"system", "signal", "max", "min", "width"}));
  std::map<std::string, std::array<double, 3>> t2v;  // system/signal -> max, min, width
  for (std::size_t i = 1; i < t2.size(); ++i)
    t2v[t2[i][0] + "/" + t2[i][1]] = {std::stod(t2[i][2]), std::stod(t2[i][3]),
                                      std::stod(t2[i][4])};
  ASSERT_EQ(t2v.size(), 9u);
  // the passive row matches the paper where the notes say it must
  EXPECT_NEAR(t2v["passive/velocity"][0], 1.003, 0.01);
  EXPECT_NEAR(t2v["passive/velocity"][1], -0.675, 0.007);
  EXPECT_NEAR(t2v["passive/deflection"][1], -5.03e-2, 5e-4);

  // Table 3 recomputed from Table 2
  const auto t3 = csv(out / "table3.csv");
  ASSERT_EQ(t3.size(), 7u);
  for (std::size_t i = 1; i < t3.size(); ++i) {
    const double wp = t2v["passive/" + t3[i][1]][2], wc = t2v[t3[i][0] + "/" + t3[i][1]][2];
    EXPECT_NEAR(std::stod(t3[i][2]), 100 * (wp - wc) / wp, 1e-5) << t3[i][0] << " " << t3[i][1];
  }

  // Table 2 consistent with the traces
  const auto tr = csv(out / "traces/fuzzy.csv");
  ASSERT_EQ(tr.size(), 5002u);  // header + 5 s at 1 kHz, both ends
  const auto header = tr[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (const char* c : {"t_s", "road_m", "body_m", "wheel_m", "deflection_m", "velocity_m_s",
                        "acceleration_m_s2", "body_accel_m_s2", "tyre_force_N", "force_N"})
    ASSERT_LT(col(c), header.size()) << c;
  double mx = -1e300, mn = 1e300;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double d = std::stod(tr[i][col("deflection_m")]);
    mx = std::max(mx, d);
    mn = std::min(mn, d);
    EXPECT_NEAR(d, std::stod(tr[i][col("body_m")]) - std::stod(tr[i][col("wheel_m")]), 1e-8);
  }
  EXPECT_NEAR(mx, t2v["fuzzy/deflection"][0], 1e-8);
  EXPECT_NEAR(mn, t2v["fuzzy/deflection"][1], 1e-8);

  // every published cell compared, the typo flagged
  const auto cmp = csv(out / "paper_comparison.csv");
  EXPECT_EQ(cmp[0][0], "system");
  EXPECT_EQ(cmp.size(), 1u + 27 + 6);
  const std::string text = [&] {
    std::ifstream in(out / "paper_comparison.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  EXPECT_NE(text.find("typo for -0.0498"), std::string::npos);

  const auto j = nlohmann::json::parse(std::ifstream(out / "metrics.json"));
  EXPECT_NEAR(j["systems"]["pid"]["deflection"]["width"].get<double>(), t2v["pid/deflection"][2],
              1e-8);
  EXPECT_EQ(j["baseline"], "passive");

  // figures: SVG and PNG with their data and scripts; the report inlines the SVGs
  for (const char* name :
       {"fuzzy_deflection", "fuzzy_velocity", "fuzzy_acceleration", "fuzzy_force", "pid_deflection",
        "pid_force", "body_acceleration", "fuzzy_mf_input1", "fuzzy_mf_output1",
        "fuzzy_surface_1_2", "fuzzy_surface_2_3"}) {
    for (const char* ext : {".svg", ".png", ".dat", ".gp"})
      EXPECT_GT(fs::file_size(out / "figures" / (std::string(name) + ext)), 100u) << name << ext;
    std::ifstream svg(out / "figures" / (std::string(name) + ".svg"));
    std::stringstream ss;
    ss << svg.rdbuf();
    const std::string text_svg = ss.str();
    EXPECT_EQ(text_svg.rfind("<?xml", 0), 0u) << name;
    EXPECT_NE(text_svg.find("</svg>"), std::string::npos) << name;
  }
  {
    std::ifstream in(out / "report.html");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string html = ss.str();
    std::size_t svgs = 0;
    for (auto p = html.find("<svg"); p != std::string::npos; p = html.find("<svg", p + 1))
      ++svgs;
    EXPECT_GE(svgs, 14u);
    EXPECT_NE(html.find("typo for -0.0498"), std::string::npos);
    // a table of contents first, linking every section and figure
    const auto toc = html.find("<nav class=toc>");
    ASSERT_NE(toc, std::string::npos);
    EXPECT_LT(toc, html.find("<h2 id=table2>"));
    for (const char* id : {"table2", "table3", "cargo", "paper", "why", "figures", "assumptions",
                           "fuzzy_acceleration", "fuzzy_surface_1_2", "body_acceleration"}) {
      EXPECT_NE(html.find("<a href=\"#" + std::string(id) + "\">"), std::string::npos) << id;
      EXPECT_TRUE(html.find(" id=" + std::string(id) + ">") != std::string::npos ||
                  html.find(" id=\"" + std::string(id) + "\">") != std::string::npos)
          << id;
    }
    // units in the tables' headers
    EXPECT_NE(html.find("<th class=l>signal [unit]</th>"), std::string::npos);
    EXPECT_NE(html.find("<td class=l>acceleration [m/s^2]</td>"), std::string::npos);
    EXPECT_NE(html.find("<th>deflection [%]</th>"), std::string::npos);
    EXPECT_NE(html.find("<th class=l>unit</th>"), std::string::npos);
    // each reason of the comparison once, the rows pointing to it
    const std::string spike = "exact model: at t = 0+ the tyre spring alone gives";
    const auto first = html.find(spike);
    ASSERT_NE(first, std::string::npos);
    EXPECT_EQ(html.find(spike, first + 1), std::string::npos);
    std::size_t pointers = 0;
    for (auto p = html.find("<a href=\"#why-"); p != std::string::npos;
         p = html.find("<a href=\"#why-", p + 1))
      ++pointers;
    EXPECT_EQ(pointers, 28u);  // every row that differs (33 cells, 5 within 2 %)
    // the only scripts are the fuzzy controller's viewer (its engine, its data, view.js), inline
    std::size_t scripts = 0;
    for (auto p = html.find("<script"); p != std::string::npos; p = html.find("<script", p + 1))
      ++scripts;
    EXPECT_EQ(scripts, 3u);
    EXPECT_EQ(html.find("<script src"), std::string::npos);
    EXPECT_NE(html.find("<section class=\"fis-view\""), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  }

  // nothing else left beside the output
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root))
    ++entries;
  EXPECT_EQ(entries, 1u);
  fs::remove_all(root);
}

// The rows of one index (data block) of a figure's .dat: blocks are separated by two blank
// lines, comments skipped.
std::vector<std::vector<double>> dat_block(const fs::path& p, int index) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  int block = 0, blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blanks == 2) ++block;
      continue;
    }
    blanks = 0;
    if (line[0] == '#' || block != index) continue;
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

// 60 s at 1 kHz: the time histories are drawn from their min/max envelope per pixel column, so
// report.html stays under 3 MB (it was 17.3 MB with every sample drawn), and every peak of the
// trace is still drawn, in the whole run and in the zoom on the first second.
TEST(Simulate, ALongRunsReportIsSmallAndKeepsEveryPeak) {
  const fs::path root = fresh_dir("ridelab_long_report");
  const fs::path out = root / "iso";
  const auto r = run("simulate data/iso-c-72kmh.toml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(fs::file_size(out / "report.html"), 3'000'000u);
  // a random road never settles: the settling times say so instead of "not settled"
  EXPECT_NE(r.out.find("settling, body 5% [s]             n/a (random road)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("not settled"), std::string::npos) << r.out;

  const auto t2 = csv(out / "table2.csv");
  for (std::size_t i = 1; i < t2.size(); ++i) {
    if (t2[i][0] == "passive") continue;  // the baseline is column 3 of the others' figures
    const fs::path dat = out / "figures" / (t2[i][0] + "_" + t2[i][1] + ".dat");
    const auto whole = dat_block(dat, 0);
    ASSERT_GT(whole.size(), 1000u) << dat;  // two rows per pixel column
    EXPECT_LE(whole.size(), 1120u) << dat;  // not the 60001 samples
    double mx = -1e300, mn = 1e300;
    for (const auto& row : whole) {
      mx = std::max(mx, row[1]);
      mn = std::min(mn, row[1]);
    }
    const double max = std::stod(t2[i][2]), min = std::stod(t2[i][3]);
    EXPECT_NEAR(mx, max, 1e-8 * std::abs(max)) << dat;
    EXPECT_NEAR(mn, min, 1e-8 * std::abs(min)) << dat;
    const auto zoom = dat_block(dat, 1);  // the first second, its envelope too
    ASSERT_EQ(zoom.size(), 600u) << dat;
    EXPECT_EQ(zoom.front()[0], 0.0);
    EXPECT_EQ(zoom.back()[0], 1.0);
  }
  {  // the zoom's envelope keeps the first second's extremes
    const auto trace = csv(out / "traces" / "fuzzy.csv");
    const auto c = static_cast<std::size_t>(
        std::find(trace[0].begin(), trace[0].end(), "deflection_m") - trace[0].begin());
    double mx = -1e300, mn = 1e300;
    for (std::size_t i = 1; i < trace.size() && std::stod(trace[i][0]) <= 1.0; ++i) {
      mx = std::max(mx, std::stod(trace[i][c]));
      mn = std::min(mn, std::stod(trace[i][c]));
    }
    double zmx = -1e300, zmn = 1e300;
    for (const auto& row : dat_block(out / "figures" / "fuzzy_deflection.dat", 1)) {
      zmx = std::max(zmx, row[1]);
      zmn = std::min(zmn, row[1]);
    }
    EXPECT_NEAR(zmx, mx, 1e-8 * std::abs(mx));
    EXPECT_NEAR(zmn, mn, 1e-8 * std::abs(mn));
  }
  // the floor of every system: the passive trace's largest and smallest sample survive
  const auto trace = csv(out / "traces" / "passive.csv");
  const auto col = static_cast<std::size_t>(
      std::find(trace[0].begin(), trace[0].end(), "body_accel_m_s2") - trace[0].begin());
  ASSERT_LT(col, trace[0].size());
  double tmax = -1e300, tmin = 1e300;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    tmax = std::max(tmax, std::stod(trace[i][col]));
    tmin = std::min(tmin, std::stod(trace[i][col]));
  }
  double dmax = -1e300, dmin = 1e300;
  for (const auto& row : dat_block(out / "figures" / "body_acceleration.dat", 0)) {
    dmax = std::max(dmax, row[1]);  // passive is the first system
    dmin = std::min(dmin, row[1]);
  }
  EXPECT_NEAR(dmax, tmax, 1e-8 * std::abs(tmax));
  EXPECT_NEAR(dmin, tmin, 1e-8 * std::abs(tmin));
  fs::remove_all(root);
}

// Every line of the terminal summary fits 100 columns, however many controllers: the
// per-controller table is printed in blocks of columns; every table names its units.
TEST(Simulate, TheSummaryFits100ColumnsWithManyControllersAndShowsUnits) {
  const fs::path root = fresh_dir("ridelab_many");
  std::ifstream in("data/paper.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string toml = ss.str();
  const std::string fis = "fis = \"paper.fis\"";
  toml.replace(toml.find(fis), fis.size(),
               "fis = \"" + fs::absolute("data/paper.fis").string() + "\"");
  for (int i = 1; i <= 7; ++i)
    toml += "\n[[controllers]]\nname = \"pid-variant-" + std::to_string(i) +
            "\"\nkind = \"pid\"\nkp = " + std::to_string(1000 * i) + "\nki = 500\nkd = 450\n";
  const fs::path scenario = root / "many.toml";
  std::ofstream(scenario) << toml;
  const auto r =
      run("simulate " + scenario.string() + " --no-figures --out " + (root / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ++n;
    if (line.rfind("wrote ", 0) == 0) continue;  // the output path is the user's
    EXPECT_LE(line.size(), 100u) << line;
  }
  EXPECT_GT(n, 50u);
  EXPECT_NE(r.out.find("  (columns 1-"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" of 10)\n"), std::string::npos) << r.out;  // 10 controllers
  // every controller is in the table: the last one's column too
  EXPECT_NE(r.out.find("pid-variant-7\n"), std::string::npos) << r.out;
  // Table 2 with the signals' units, Table 3 in %
  EXPECT_NE(r.out.find("  passive        deflection [m]  "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("acceleration [m/s^2]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("system         deflection [%]  velocity [%]  acceleration [%]"),
            std::string::npos)
      << r.out;
  // a step: the settling times are numbers
  EXPECT_EQ(r.out.find("n/a (random road)"), std::string::npos);
  fs::remove_all(root);
}

// Seven controllers, four of them with a FIS (each with its membership plots and surfaces):
// the report still under 3 MB, the inlined SVG compacted (its empty groups dropped, gnuplot's
// group styles as classes of the page), the figures in figures/ as gnuplot wrote them.
TEST(Simulate, AReportOfManyControllersStaysUnder3MB) {
  const fs::path root = fresh_dir("ridelab_many_report");
  const auto r = run("simulate data/tune.toml --out " + (root / "t").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(fs::file_size(root / "t" / "report.html"), 3'000'000u);
  std::ifstream in(root / "t" / "report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("<g class=g1>"), std::string::npos);
  EXPECT_NE(html.find("svg g.g1 {"), std::string::npos);
  // a fuzzy controller's surfaces are its viewer's (turnable, in the page once per controller);
  // the contour maps stay in figures/, linked (HtmlSvg.* test their compaction when inlined)
  const auto surface = html.find("<figure id=\"fuzzy_surface_1_2\">");
  ASSERT_NE(surface, std::string::npos);
  const std::string cells = html.substr(surface, html.find("</figure>", surface) - surface);
  EXPECT_NE(cells.find("href=\"figures/fuzzy_surface_1_2.svg\""), std::string::npos);
  std::size_t viewers = 0;
  for (auto p = html.find("<section class=\"fis-view\" id=\"viewer-"); p != std::string::npos;
       p = html.find("<section class=\"fis-view\" id=\"viewer-", p + 1))
    ++viewers;
  EXPECT_EQ(viewers, 4u);  // fuzzy_paper, fuzzy, blend, fuzzy_pid
  std::ifstream svg(root / "t" / "figures" / "fuzzy_surface_1_2.svg");
  std::stringstream sv;
  sv << svg.rdbuf();
  EXPECT_NE(sv.str().find("<polygon fill = 'rgb("), std::string::npos);
  fs::remove_all(root);
}

// The paper's step: A1-A2 jumps to k2|W|/m2 = 75 m/s^2 at t = 0+ and is below 23 m/s^2 after;
// the figure clips its axis there and writes the 75 on the plot; the zoom shows the first second.
TEST(Reproduce, TheStartSpikeIsMarkedNotFlatteningThePlot) {
  const fs::path root = fresh_dir("ridelab_spike");
  const auto r = run("reproduce --out " + (root / "p").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(root / "p" / "figures" / "fuzzy_acceleration.gp");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string gp = ss.str();
  EXPECT_NE(gp.find("off scale: 75 m/s^2 at t = 0 s"), std::string::npos) << gp;
  const auto y = gp.find("set yrange [");
  ASSERT_NE(y, std::string::npos) << gp;
  const double top = std::stod(gp.substr(gp.find(':', y) + 1));
  EXPECT_LT(top, 20.0) << gp;                        // the rest's range, not the spike's
  EXPECT_NE(gp.find("index 1"), std::string::npos);  // the zoom panel
  EXPECT_NE(gp.find("the first second"), std::string::npos);
  // the deflection has no such start: autoscaled
  std::ifstream din(root / "p" / "figures" / "fuzzy_deflection.gp");
  std::stringstream ds;
  ds << din.rdbuf();
  EXPECT_EQ(ds.str().find("off scale"), std::string::npos);
  fs::remove_all(root);
}

TEST(Reproduce, WithoutGnuplotStillWritesDataAndReport) {
  const fs::path root = fresh_dir("ridelab_reproduce_nognuplot");
  const auto r = run("reproduce --out " + (root / "p").string(), "", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.err;
  // one line for every missing figure, the reason once
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ridelab: figures not drawn: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("gnuplot is not installed (Debian: apt-get install gnuplot-nox) (all)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(root / "p" / "figures" / "fuzzy_deflection.dat"));
  EXPECT_TRUE(fs::exists(root / "p" / "figures" / "fuzzy_deflection.gp"));
  EXPECT_FALSE(fs::exists(root / "p" / "figures" / "fuzzy_deflection.svg"));
  std::ifstream in(root / "p" / "report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("not drawn: gnuplot is not installed"), std::string::npos);
  fs::remove_all(root);
}

// The paper's fuzzy force zig-zags at 500 Hz after the step (docs/metrics.md, chatter): the
// terminal warns, the report says so beside it, metrics.json has the numbers; passive and the
// PID are not flagged.
TEST(Reproduce, FlagsTheFuzzyForceChatter) {
  const fs::path root = fresh_dir("ridelab_reproduce_chatter");
  const auto r = run("reproduce --no-figures --out " + (root / "p").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\nwarning: fuzzy: the force chatters (flips on "), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("warning: passive"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning: pid"), std::string::npos) << r.out;

  const auto j = nlohmann::json::parse(std::ifstream(root / "p" / "metrics.json"));
  const auto& fuzzy = j["systems"]["fuzzy"]["ride"];
  ASSERT_TRUE(fuzzy["chatter"].is_boolean());
  EXPECT_TRUE(fuzzy["chatter"].get<bool>());
  ASSERT_TRUE(fuzzy["chatter_flip_count"].is_number_integer());
  EXPECT_GT(fuzzy["chatter_flip_count"].get<long long>(), 100);
  EXPECT_GT(fuzzy["chatter_zigzag_share"].get<double>(), 0.05);
  EXPECT_LT(fuzzy["chatter_first_s"].get<double>(), fuzzy["chatter_last_s"].get<double>());
  EXPECT_NEAR(fuzzy["chatter_flip_share"].get<double>(),
              fuzzy["chatter_flip_count"].get<double>() /
                  (j["systems"]["fuzzy"]["samples"].get<double>() - 2),
              1e-12);
  EXPECT_GT(fuzzy["force_rms_above_50hz_N"].get<double>(), 0);
  EXPECT_NEAR(fuzzy["force_hf_share"].get<double>(),
              fuzzy["force_rms_above_50hz_N"].get<double>() / fuzzy["force_rms_N"].get<double>(),
              1e-12);
  for (const char* quiet : {"passive", "pid"}) {
    const auto& q = j["systems"][quiet]["ride"];
    EXPECT_FALSE(q["chatter"].get<bool>()) << quiet;
    EXPECT_EQ(q["chatter_zigzag_share"].get<double>(), 0.0) << quiet;
  }
  // passive: no force, no flip (the times are null)
  EXPECT_EQ(j["systems"]["passive"]["ride"]["chatter_flip_count"].get<long long>(), 0);
  EXPECT_TRUE(j["systems"]["passive"]["ride"]["chatter_first_s"].is_null());

  std::ifstream in(root / "p" / "report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("<p class=chatter>Warning: fuzzy: the force chatters (flips on "),
            std::string::npos);
  EXPECT_NE(html.find("<th>fuzzy<br><span class=chatter"), std::string::npos);
  EXPECT_NE(html.find("<th>passive</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>pid</th>"), std::string::npos);
  EXPECT_EQ(html.find("Warning: passive"), std::string::npos);
  EXPECT_EQ(html.find("Warning: pid"), std::string::npos);
  fs::remove_all(root);
}

TEST(FisPlot, DrawsFigures2And3ForAnyFis) {
  const fs::path root = fresh_dir("ridelab_fis_plot");
  const auto r = run("fis plot data/paper.fis --out " + (root / "f").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"mf_input1", "mf_input2", "mf_input3", "mf_output1", "surface_1_2",
                           "surface_1_3", "surface_2_3"})
    EXPECT_GT(fs::file_size(root / "f" / (std::string(name) + ".svg")), 1000u) << name;
  const auto bad = run("fis plot /nonexistent.fis --out " + (root / "g").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(root / "g"));
  fs::remove_all(root);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1))
    ++n;
  return n;
}

// Membership plots: a colour per term, the legend outside the plot, the x axis exactly on the
// range and named with its unit; surfaces: a contour map with a colour bar that names its unit.
TEST(FisPlot, MembershipAndSurfacePlotsReadWell) {
  const fs::path root = fresh_dir("ridelab_fis_plot_style");
  const auto r = run("fis plot data/paper.fis --out " + (root / "f").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string mf = text_of(root / "f" / "mf_input3.gp");
  EXPECT_NE(mf.find("set key outside right top"), std::string::npos) << mf;
  EXPECT_NE(mf.find("set xrange [-0.1:0.1]"), std::string::npos) << mf;
  EXPECT_NE(mf.find("set xlabel \"acceleration [FIS units]\""), std::string::npos) << mf;
  const std::string five = text_of(root / "f" / "mf_input1.gp");  // five terms
  for (const char* colour : {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"})
    EXPECT_EQ(count_of(five, std::string("lc rgb '") + colour + "'"), 2u) << colour;  // SVG, PNG
  const std::string surface = text_of(root / "f" / "surface_1_2.gp");
  EXPECT_NE(surface.find("set contour base"), std::string::npos) << surface;
  EXPECT_NE(surface.find("set cblabel \"force [FIS units]\""), std::string::npos) << surface;
  EXPECT_NE(surface.find("set xrange [-1:1]"), std::string::npos) << surface;
  fs::remove_all(root);
}

// In a run, a fuzzy controller's FIS is drawn in the signals' units through its scaling.
TEST(Simulate, AFuzzyControllersFisIsDrawnInPhysicalUnits) {
  const fs::path root = fresh_dir("ridelab_fis_units");
  const fs::path s = root / "scaled.toml";
  std::ofstream(s) << "name = \"scaled\"\n[simulation]\nduration_s = 1\n"
                      "[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n"
                      "[[controllers]]\nname = \"fz\"\nkind = \"fuzzy\"\nfis = \""
                   << fs::absolute("data/paper.fis").string()
                   << "\"\ninput_scale = [20, 1, 0.5]\noutput_scale = 1.5\n";
  const auto r = run("simulate " + s.string() + " --out " + (root / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path fig = root / "out" / "figures";
  const std::string in1 = text_of(fig / "fz_mf_input1.gp");
  EXPECT_NE(in1.find("set xlabel \"x1 - x2 [m] = deflection / 20\""), std::string::npos) << in1;
  EXPECT_NE(in1.find("set xrange [-0.05:0.05]"), std::string::npos) << in1;
  const std::string in3 = text_of(fig / "fz_mf_input3.gp");
  EXPECT_NE(in3.find("set xlabel \"a1 - a2 [m/s^2] = acceleration / 0.5\""), std::string::npos)
      << in3;
  EXPECT_NE(in3.find("set xrange [-0.2:0.2]"), std::string::npos) << in3;
  const std::string out1 = text_of(fig / "fz_mf_output1.gp");
  EXPECT_NE(out1.find("set xlabel \"u [N] = 1.5 force\""), std::string::npos) << out1;
  EXPECT_NE(out1.find("set xrange [-7500:7500]"), std::string::npos) << out1;
  const std::string surface = text_of(fig / "fz_surface_1_2.gp");
  EXPECT_NE(surface.find("set cblabel \"u [N] = 1.5 force\""), std::string::npos) << surface;
  EXPECT_NE(surface.find("set ylabel \"v1 - v2 [m/s] = velocity\""), std::string::npos) << surface;
  fs::remove_all(root);
}

TEST(FisPlot, WithoutGnuplotOneLineSaysWhichFiguresAndWhy) {
  const fs::path root = fresh_dir("ridelab_fis_plot_nognuplot");
  const auto r =
      run("fis plot data/paper.fis --out " + (root / "f").string(), "", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err,
            "ridelab: figures not drawn: 7 of 7 (their .dat data and .gp scripts are written): "
            "gnuplot is not installed (Debian: apt-get install gnuplot-nox) (all)\n");
  EXPECT_TRUE(fs::exists(root / "f" / "mf_input1.gp"));
  fs::remove_all(root);
}

TEST(Simulate, BadScenarioExitsTwoAndLeavesNothing) {
  const fs::path root = fresh_dir("ridelab_simulate_bad");
  const fs::path bad = root / "bad.toml";
  std::ofstream(bad)
      << "[simulation]\nstep_s = -1\n[[controllers]]\nname=\"p\"\nkind=\"passive\"\n";
  const auto r = run("simulate " + bad.string() + " --out " + (root / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.toml:2: simulation.step_s: expected a positive number"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(root / "out"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root))
    ++entries;
  EXPECT_EQ(entries, 1u);  // only bad.toml
  fs::remove_all(root);
}

TEST(Simulate, AnyScenarioWritesItsResults) {
  const fs::path root = fresh_dir("ridelab_simulate");
  const fs::path s = root / "bump.toml";
  std::ofstream(s) << "name = \"bump\"\n[simulation]\nduration_s = 2\n[road]\nkind = \"bump\"\n"
                      "height_m = 0.1\nlength_m = 2\nspeed_m_per_s = 10\n"
                      "[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n"
                      "[[controllers]]\nname = \"pid\"\nkind = \"pid\"\n";
  const auto r = run("simulate " + s.string() + " --out " + (root / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(root / "out" / "traces" / "pid.csv"));
  EXPECT_TRUE(fs::exists(root / "out" / "table3.csv"));
  EXPECT_EQ(r.out.find("chatters ("), std::string::npos) << r.out;  // passive and the PID
  EXPECT_FALSE(fs::exists(root / "out" / "paper_comparison.csv"));
  // run again over the old result: replaced whole
  EXPECT_EQ(run("simulate " + s.string() + " --out " + (root / "out").string()).code, 0);
  fs::remove_all(root);
}

}  // namespace
