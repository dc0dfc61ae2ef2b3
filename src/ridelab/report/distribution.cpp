#include "ridelab/report/distribution.hpp"

#include <fstream>
#include <sstream>

#include "ridelab/report/files.hpp"

namespace ridelab::report {

Figure distribution_figure(const std::filesystem::path& dir, const std::string& metric,
                           const std::vector<DistributionBox>& boxes) {
  Figure f;
  f.name = "distribution_" + metric;
  f.title = metric + " per controller";
  f.caption = "Box p5-p95 with the median, whiskers to the extremes, p99 (dot) and mean (x)";
  {
    std::ofstream dat(dir / (f.name + ".dat"));
    std::size_t i = 0;
    for (const DistributionBox& b : boxes)
      dat << ++i << "," << csv_number(b.p5) << "," << csv_number(b.min) << "," << csv_number(b.max)
          << "," << csv_number(b.p95) << "," << csv_number(b.p50) << "," << csv_number(b.p99) << ","
          << csv_number(b.mean) << "," << gnuplot::quote(b.label) << "\n";
  }
  std::ostringstream body;
  body << "set datafile separator ','\nset title " << gnuplot::quote(f.title)
       << " noenhanced\nset ylabel " << gnuplot::quote(metric)
       << " noenhanced\nset xtics noenhanced\nset grid ytics\n"
       << "set xrange [0.4:" << static_cast<double>(boxes.size()) + 0.6
       << "]\nset boxwidth 0.5\nset key outside\n"
       << "plot '" << f.name << ".dat' using 1:2:3:4:5:xticlabels(9) with candlesticks "
       << "whiskerbars 0.5 lw 2 title 'p5-p95, min-max', \\\n"
       << "  '' using 1:6:6:6:6 with candlesticks lt -1 lw 2 title 'p50', \\\n"
       << "  '' using 1:7 with points pt 7 ps 1.2 title 'p99', \\\n"
       << "  '' using 1:8 with points pt 2 ps 1.2 title 'mean'\n";
  return gnuplot::run(dir, f, gnuplot::terminal_block(f.name, body.str()));
}

}  // namespace ridelab::report
