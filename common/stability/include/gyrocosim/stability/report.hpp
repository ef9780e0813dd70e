#pragma once
// What gyro-stability prints: a readable table with the section-4 verdict, or one JSON object,
// and optionally a PNG map of the admissible region drawn by gnuplot.
#include <string>

#include "gyrocosim/stability/box_analysis.hpp"

namespace gyrocosim::stability {

// Exactly the keys: holds, min_a11, min_delta, a33_star, min_delta_star, max_phi_m_deg,
// max_vn_m, max_ve_m, p_min, s_interval, max_real_eig. Extrema are {"value", "at": {"phi_deg",
// "vn", "ve"}}. null where a value does not exist: a33_star, min_delta_star and p_min for the
// single rotor; p_min when the conditions fail; a max_* when the conditions fail already at
// size 0 (a max_* that holds up to its cap reports the cap); s_interval when no s is admissible.
std::string report_json(const Section2& model, const BoxReport& report);

// "Section 4 verdict: conditions (2.19) HOLD on |phi| <= 85 deg, ..." or FAIL with the worst point.
std::string verdict_line(const BoxReport& report);

std::string report_table(const Section2& model, const BoxReport& report, const std::string& scenario_name);

// The (phi, v_N) plane, |phi| <= 89.9 deg, coloured by the first condition that fails for some
// |v_E| <= v_Em, with the box drawn on it. Runs gnuplot; throws std::runtime_error if gnuplot
// fails or the file is not written.
void write_admissible_map_png(const Section2& model, const BoxReport& report, const std::string& path);

}  // namespace gyrocosim::stability
