#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
// Angles in degrees against time, one panel each; torques on one panel.
const char* kScript = R"(set terminal pngcairo size 1200,900 noenhanced
set datafile separator ','
set key autotitle columnhead
set grid
set xlabel 't [s]'
set output 'angles.png'
set multiplot layout 4,1 title 'gyrosphere errors [deg]'
plot 'truth.csv' using 2:($3*180/pi) with lines lw 1.5 title 'alpha'
plot 'truth.csv' using 2:($4*180/pi) with lines lw 1.5 title 'beta'
plot 'truth.csv' using 2:($5*180/pi) with lines lw 1.5 title 'gamma'
plot 'truth.csv' using 2:($6*180/pi) with lines lw 1.5 title 'delta'
unset multiplot
set output 'torques.png'
set multiplot layout 4,1 title 'correction torques [N m]'
plot 'torques.csv' using 2:3 with lines lw 1.5 title 'M_zeta'
plot 'torques.csv' using 2:4 with lines lw 1.5 title 'M_x*'
plot 'torques.csv' using 2:5 with lines lw 1.5 title 'M_z'
plot 'torques.csv' using 2:6 with lines lw 1.5 title 'M_y1'
unset multiplot
)";
}  // namespace

bool make_plots(const std::string& dir) {
  const std::string script = dir + "/plots.gp";
  {
    std::ofstream out(script);
    out << kScript;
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
