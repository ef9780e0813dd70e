#include "gyrocosim/stability/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "gyrocosim/config/json.hpp"

namespace gyrocosim::stability {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;
constexpr const char* kConditionNames[4] = {"a11", "Delta", "a33*", "Delta*"};

std::string fmt(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string json_extremum(const std::optional<Extremum>& e) {
  using config::json_number;
  if (!e) return "null";
  return "{\"value\": " + json_number(e->value) + ", \"at\": {\"phi_deg\": " + json_number(e->at.phi * kRadToDeg) +
         ", \"vn\": " + json_number(e->at.vn) + ", \"ve\": " + json_number(e->at.ve) + "}}";
}

std::optional<Extremum> minimum(const BoxReport& r, std::size_t j) {
  if (j < r.minima.size()) return r.minima[j];
  return std::nullopt;
}

std::string where(const BoxPoint& p) {
  return "phi = " + fmt("%.4g", p.phi * kRadToDeg) + " deg, v_N = " + fmt("%.5g", p.vn) +
         " m/s, v_E = " + fmt("%.5g", p.ve) + " m/s";
}

std::string box_text(const Box& b) {
  return "|phi| <= " + fmt("%g", b.phi_max * kRadToDeg) + " deg, |v_N| <= " + fmt("%g", b.vn_max) +
         " m/s, |v_E| <= " + fmt("%g", b.ve_max) + " m/s";
}

std::string limit_text(const BoxLimit& l, bool phi) {
  const char* unit = phi ? " deg" : " m/s";
  const double scale = phi ? kRadToDeg : 1.0;
  if (!l.value) return "none (the conditions fail already at size 0)";
  if (l.at_cap) return "holds up to the cap " + fmt("%g", *l.value * scale) + unit;
  return fmt(phi ? "%.6f" : "%.4f", *l.value * scale) + unit;
}

}  // namespace

std::string report_json(const Section2& model, const BoxReport& r) {
  using config::json_number;
  (void)model;
  const auto limit = [](const BoxLimit& l, double scale) {
    return l.value ? json_number(*l.value * scale) : std::string("null");
  };
  std::string s = "{";
  s += "\"holds\": " + std::string(r.holds ? "true" : "false");
  s += ", \"min_a11\": " + json_extremum(minimum(r, kA11));
  s += ", \"min_delta\": " + json_extremum(minimum(r, kDelta));
  s += ", \"a33_star\": " + json_extremum(minimum(r, kA33Star));
  s += ", \"min_delta_star\": " + json_extremum(minimum(r, kDeltaStar));
  s += ", \"max_phi_m_deg\": " + limit(r.max_phi, kRadToDeg);
  s += ", \"max_vn_m\": " + limit(r.max_vn, 1.0);
  s += ", \"max_ve_m\": " + limit(r.max_ve, 1.0);
  s += ", \"p_min\": " + (r.p_min ? json_number(r.p_min->value) : std::string("null"));
  s += ", \"s_interval\": " +
       (r.s_interval ? "[" + json_number(r.s_interval->lo) + ", " + json_number(r.s_interval->hi) + "]"
                     : std::string("null"));
  s += ", \"max_real_eig\": " + json_extremum(r.max_real_eig);
  s += "}";
  return s;
}

std::string verdict_line(const BoxReport& r) {
  const char* which = r.single_rotor ? "(3.3)" : "(2.19)";
  std::string line = std::string("Section 4 verdict: conditions ") + which + (r.holds ? " HOLD" : " FAIL") + " on " +
                     box_text(r.box);
  if (!r.holds) {
    for (std::size_t j = 0; j < r.minima.size(); ++j) {
      if (!(r.minima[j].value > 0.0)) {
        line += std::string("; ") + kConditionNames[j] + " = " + fmt("%.6g", r.minima[j].value) + " at " +
                where(r.minima[j].at);
      }
    }
  }
  return line;
}

std::string report_table(const Section2& m, const BoxReport& r, const std::string& scenario_name) {
  std::ostringstream o;
  const model::LawGains& g = m.gains();
  o << "gyro-stability: " << scenario_name << "\n";
  if (m.single_rotor()) {
    o << "Single-rotor gyroscope (section 3): H = 2B = " << fmt("%g", m.H()) << ", K = " << fmt("%g", g.K)
      << ", mu = " << fmt("%g", g.mu) << ", s = " << fmt("%g", m.s()) << "\n";
    o << "  (2.5) eps1 = " << fmt("%.6g", m.eps1()) << " 1/s, omega1 = " << fmt("%.6g", m.omega1()) << " 1/s\n";
  } else {
    o << "Two-rotor gyrosphere: H = " << fmt("%g", m.H()) << ", Xi = " << fmt("%g", m.Xi()) << ", kappa = "
      << fmt("%g", m.gyro().kappa) << ", K = " << fmt("%g", g.K) << ", mu = " << fmt("%g", g.mu)
      << ", sigma = " << fmt("%g", g.sigma) << ", s = " << fmt("%g", m.s()) << "\n";
    o << "  (2.5) eps1 = " << fmt("%.6g", m.eps1()) << " 1/s, omega1 = " << fmt("%.6g", m.omega1())
      << " 1/s;  (2.10) eps2 = " << fmt("%.6g", m.eps2()) << " 1/s, omega2 = " << fmt("%.6g", m.omega2()) << " 1/s\n";
  }
  o << "Box: " << box_text(r.box) << "\n\n";
  o << (m.single_rotor() ? "Condition (3.3)" : "Condition (2.19)")
    << "   minimum on the box   at phi [deg]   v_N [m/s]   v_E [m/s]\n";
  for (std::size_t j = 0; j < r.minima.size(); ++j) {
    const Extremum& e = r.minima[j];
    char row[160];
    std::snprintf(row, sizeof row, "  %-8s > 0   %16.6e   %12.4f   %9.3f   %9.3f   %s\n", kConditionNames[j], e.value,
                  e.at.phi * kRadToDeg, e.at.vn, e.at.ve, e.value > 0.0 ? "ok" : "FAILS");
    o << row;
  }
  o << "\n";
  o << "Largest phi_m (v_Nm, v_Em as given):   " << limit_text(r.max_phi, true) << "\n";
  o << "Largest v_Nm  (phi_m, v_Em as given):  " << limit_text(r.max_vn, false) << "\n";
  o << "Largest v_Em  (phi_m, v_Nm as given):  " << limit_text(r.max_ve, false) << "\n";
  if (!m.single_rotor()) {
    o << "Smallest p of (2.14) for the last inequality of (2.18): ";
    if (r.p_min) {
      o << "p > " << fmt("%.6g", r.p_min->value) << " (tight at " << where(r.p_min->at) << ")\n";
    } else {
      o << "none (the conditions (2.19) fail on the box)\n";
    }
  }
  o << "Admissible s on the box ((2.6): s > " << fmt("%.6g", s_lower_bound_26(m.H(), g)) << "): ";
  if (r.s_interval) {
    o << "[" << fmt("%.6g", r.s_interval->lo) << ", " << fmt("%.6g", r.s_interval->hi) << "] 1/s"
      << (r.s_interval->hi_at_cap ? " (upper end at the scan cap)" : "")
      << (r.s_interval->runs > 1 ? " (one of several admissible ranges)" : "") << "\n";
  } else {
    o << "none\n";
  }
  o << "Largest real part of the frozen-time eigenvalues of " << (m.single_rotor() ? "(3.2)" : "(1.7)") << ": "
    << fmt("%.6e", r.max_real_eig.value) << " 1/s at " << where(r.max_real_eig.at) << "\n\n";
  o << verdict_line(r) << "\n";
  return o.str();
}

void write_admissible_map_png(const Section2& m, const BoxReport& r, const std::string& path) {
  if (path.find('\'') != std::string::npos || path.find('\n') != std::string::npos) {
    throw std::runtime_error("--png " + path + ": the file name must not contain quotes or newlines");
  }
  const double phi_cap = kPhiCapDeg / kRadToDeg;
  double v_span = std::max(2.0 * r.box.vn_max, 100.0);
  if (r.max_vn.value && !r.max_vn.at_cap) v_span = std::max(v_span, 1.25 * *r.max_vn.value);
  const int n_phi = 181, n_vn = 121, n_ve = 21;
  std::ostringstream data;
  for (int i = 0; i < n_phi; ++i) {
    const double phi = phi_cap * (2.0 * i / (n_phi - 1) - 1.0);
    for (int j = 0; j < n_vn; ++j) {
      const double vn = v_span * (2.0 * j / (n_vn - 1) - 1.0);
      int code = 0;  // 0: all hold for every v_E; else 1 + the first failing condition
      for (int k = 0; k < n_ve && code == 0; ++k) {
        const double ve = n_ve > 1 && r.box.ve_max > 0.0 ? r.box.ve_max * (2.0 * k / (n_ve - 1) - 1.0) : 0.0;
        const Conditions219 q = m.conditions(phi, vn, ve);
        for (int c = 0; c < m.condition_count(); ++c) {
          if (!(q[static_cast<std::size_t>(c)] > 0.0)) {
            code = c + 1;
            break;
          }
        }
      }
      data << phi * kRadToDeg << ' ' << vn << ' ' << code << '\n';
    }
    data << '\n';
  }
  FILE* gp = popen("gnuplot", "w");
  if (!gp) throw std::runtime_error("--png " + path + ": cannot start gnuplot");
  std::ostringstream s;
  s << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 1000,700 } "
       "else { set terminal png size 1000,700 }\n"
    << "set output '" << path << "'\n"
    << "set title 'Admissible region of " << (m.single_rotor() ? "(3.3)" : "(2.19)") << " for |v_E| <= "
    << fmt("%g", r.box.ve_max) << " m/s (rectangle: the box)'\n"
    << "set xlabel 'phi [deg]'\nset ylabel 'v_N [m/s]'\n"
    << "set xrange [" << -kPhiCapDeg << ":" << kPhiCapDeg << "]\nset yrange [" << -v_span << ":" << v_span << "]\n"
    << "set palette defined (0 '#4daf4a', 1 '#e41a1c', 2 '#ff7f00', 3 '#984ea3', 4 '#377eb8') maxcolors 5\n"
    << "set rmargin 16\n"
    << "set cbrange [-0.5:4.5]\n"
    << "set cbtics ('all hold' 0, 'a11 <= 0' 1, 'Delta <= 0' 2, 'a33* <= 0' 3, 'Delta* <= 0' 4)\n"
    << "set object 1 rect from " << -r.box.phi_max * kRadToDeg << "," << -r.box.vn_max << " to "
    << r.box.phi_max * kRadToDeg << "," << r.box.vn_max << " front fillstyle empty border lc rgb 'black' lw 2\n"
    << "$map << EOD\n"
    << data.str() << "EOD\n"
    << "plot $map using 1:2:3 with image notitle\n"
    << "set output\n";
  const std::string script = s.str();
  const bool written = std::fwrite(script.data(), 1, script.size(), gp) == script.size();
  const int status = pclose(gp);
  if (!written || status != 0) {
    throw std::runtime_error("--png " + path + ": gnuplot failed (status " + std::to_string(status) + ")");
  }
  std::ifstream check(path, std::ios::binary | std::ios::ate);
  if (!check || check.tellg() <= 0) throw std::runtime_error("--png " + path + ": gnuplot wrote no file");
}

}  // namespace gyrocosim::stability
