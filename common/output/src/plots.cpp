#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
// Angles in degrees and torques against time, one panel each.
const char* kScript = R"(set terminal pngcairo size 1200,900 noenhanced
set datafile separator ','
set key autotitle columnhead
set grid
set xlabel 't [s]'
set output 'angles.png'
set multiplot layout 4,1 title 'gyrosphere errors [deg]'.outside_note
plot 'truth.csv' using 2:($3*180/pi) with lines lw 1.5 title 'alpha'
plot 'truth.csv' using 2:($4*180/pi) with lines lw 1.5 title 'beta'
plot 'truth.csv' using 2:($5*180/pi) with lines lw 1.5 title 'gamma'
plot 'truth.csv' using 2:($6*180/pi) with lines lw 1.5 title 'delta'
unset multiplot
set output 'torques.png'
set multiplot layout 4,1 title 'correction torques [N m]'.outside_note
plot 'torques.csv' using 2:3 with lines lw 1.5 title 'M_zeta'
plot 'torques.csv' using 2:4 with lines lw 1.5 title 'M_x*'
plot 'torques.csv' using 2:5 with lines lw 1.5 title 'M_z'
plot 'torques.csv' using 2:6 with lines lw 1.5 title 'M_y1'
unset multiplot
)";
// The steps outside the region of (2.19), shaded on every panel behind the curves (a line
// where an interval is a single step, which a rectangle of width 0 would not show).
std::string outside_marks(const stability::Certificate& c) {
  std::ostringstream o;
  o.precision(17);
  if (c.outside.empty()) {
    o << "outside_note = ''\n";
    return o.str();
  }
  o << "outside_note = '  (shaded: " << c.steps_outside << " steps outside the conditions (2.19)";
  if (c.intervals_outside > static_cast<std::int64_t>(c.outside.size())) {
    o << "; the first " << c.outside.size() << " of " << c.intervals_outside << " intervals";
  }
  o << ")'\n";
  for (const stability::OutsideInterval& i : c.outside) {
    if (i.to_t_s > i.from_t_s) {
      o << "set object rect from first " << i.from_t_s << ", graph 0 to first " << i.to_t_s
        << ", graph 1 behind fillcolor rgb '#f2b0b0' fillstyle solid 0.6 noborder\n";
    } else {
      o << "set arrow from first " << i.from_t_s << ", graph 0 to first " << i.from_t_s
        << ", graph 1 nohead back linecolor rgb '#d04040'\n";
    }
  }
  return o.str();
}

}  // namespace

bool make_plots(const std::string& dir, const stability::Certificate& certificate) {
  const std::string script = dir + "/plots.gp";
  {
    std::ofstream out(script);
    out << outside_marks(certificate) << kScript;
    if (!out) {
      std::cerr << "plots: cannot write " << script << "\n";
      return false;
    }
  }
  const std::string command = "cd '" + dir + "' && gnuplot plots.gp > plots.log 2>&1";
  const int rc = std::system(command.c_str());
  if (rc != 0) {
    std::cerr << "plots: gnuplot failed (exit " << rc << "); see " << dir << "/plots.log\n";
    return false;
  }
  std::remove((dir + "/plots.log").c_str());
  return true;
}

}  // namespace gyrocosim::output
