#include "reproduction/thesis_values.hpp"

#include <limits>
#include <stdexcept>

namespace pmbc::reproduction {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// Transcribed from the OCR of W89 chapter 6 (thesis/williams-1989-pmbc-wastewater-ph.txt,
// lines about 2850-3900); SPEC 3 lists the same numbers. Per entry: id, source, what, the
// OCR's text, the numbers, the study, the cases (coordinate, label), the seed (-1: not
// stated), the measure, and how many runs the number stands for.
//  - Table 6.4 reports the IAE over 0-1700 s (6.5's text), so iae_0_1700; its three runs
//    per column have unnamed seeds ("3 different random number seeds"). The OCR's third
//    "+" entry of the pH-bias row is "50^.1": a lost digit, NaN here.
//  - Tables 6.5 and 6.6 and sections 6.7 and 6.9 do not state their window: the listing's
//    (control instants after 200 s to the end), iae.
//  - 6.2's levels are the true effluent pH's extremes of the step run (its plateaus).
const std::vector<ThesisValue>& ThesisValues() {
  // One entry per three lines, as a table.
  // clang-format off
  static const std::vector<ThesisValue> values = {
      {"s6.2/peak", "6.2 (text)",
       "step: the effluent pH levels near 12.3 after the 400 s upset (offset 5.3)",
       "12.3", {12.3}, "section-6-4", {{"case", "step"}}, -1, "ph_out_max", 1},
      {"s6.2/trough", "6.2 (text)",
       "step: the effluent pH levels near 4.5 after the 1200 s upset (offset 2.5)",
       "4.5", {4.5}, "section-6-4", {{"case", "step"}}, -1, "ph_out_min", 1},
      {"t6.4/none/+", "Table 6.4",
       "no additional errors, \"+\" column (3 runs)",
       "666.3,625.3,563.2", {666.3, 625.3, 563.2}, "table-6-4", {{"case", "none"}}, -1, "iae_0_1700", 1},
      {"t6.4/none/-", "Table 6.4",
       "no additional errors, \"-\" column (3 runs)",
       "587.8.594.8,479.4", {587.8, 594.8, 479.4}, "table-6-4", {{"case", "none"}}, -1, "iae_0_1700", 1},
      {"t6.4/base/+", "Table 6.4",
       "+ base concentration mismatch (0.1093 M for 0.1 M), \"+\" column (3 runs)",
       "655.1,620.9,572.9", {655.1, 620.9, 572.9}, "table-6-4", {{"case", "base"}}, -1, "iae_0_1700", 1},
      {"t6.4/base/-", "Table 6.4",
       "+ base concentration mismatch (0.1093 M for 0.1 M), \"-\" column (3 runs)",
       "597.7,590.4,475.7", {597.7, 590.4, 475.7}, "table-6-4", {{"case", "base"}}, -1, "iae_0_1700", 1},
      {"t6.4/volume/+", "Table 6.4",
       "+ mixer volume mismatch (0.0221 L for 0.02 L), \"+\" column (3 runs)",
       "675.1,634.6,573.3", {675.1, 634.6, 573.3}, "table-6-4", {{"case", "volume"}}, -1, "iae_0_1700", 1},
      {"t6.4/volume/-", "Table 6.4",
       "+ mixer volume mismatch (0.0221 L for 0.02 L), \"-\" column (3 runs)",
       "606.2,587.3,480.3", {606.2, 587.3, 480.3}, "table-6-4", {{"case", "volume"}}, -1, "iae_0_1700", 1},
      {"t6.4/ph-bias/+", "Table 6.4",
       "+ effluent pH calibration error (+-0.67), \"+\" column (3 runs)",
       "6 3 1 . 0 , 577 . 9 , 50^ . 1", {631.0, 577.9, kNaN}, "table-6-4", {{"case", "ph-bias-plus"}}, -1, "iae_0_1700", 1},
      {"t6.4/ph-bias/-", "Table 6.4",
       "+ effluent pH calibration error (+-0.67), \"-\" column (3 runs)",
       "721. 9 , 660 . 5 , 589 . 2", {721.9, 660.5, 589.2}, "table-6-4", {{"case", "ph-bias-minus"}}, -1, "iae_0_1700", 1},
      {"t6.4/flow-bias/+", "Table 6.4",
       "+ flow-meter calibration error (+-0.095 L/min; the table: base flow meter), \"+\" column (3 runs)",
       "585.3,570.7,520.1", {585.3, 570.7, 520.1}, "table-6-4", {{"case", "flow-bias-plus"}}, -1, "iae_0_1700", 1},
      {"t6.4/flow-bias/-", "Table 6.4",
       "+ flow-meter calibration error (+-0.095 L/min; the table: base flow meter), \"-\" column (3 runs)",
       "708.5,669.1,603.8", {708.5, 669.1, 603.8}, "table-6-4", {{"case", "flow-bias-minus"}}, -1, "iae_0_1700", 1},
      {"s6.5/mean-none", "6.5 (text)",
       "average IAE, no modelling or calibration errors (0-1700 s)",
       "586.1", {586.1}, "table-6-4", {{"case", "none"}}, -1, "iae_0_1700", 6},
      {"s6.5/mean-errors", "6.5 (text)",
       "average IAE with every error, + and - (0-1700 s)",
       "609.6", {609.6}, "table-6-4", {{"case", "flow-bias-plus|flow-bias-minus"}}, -1, "iae_0_1700", 6},
      {"s6.5/percent", "6.5 (text)",
       "increase of the average IAE from no errors to every error [%]",
       "4Z", {4.0}, "table-6-4", {{"case", "flow-bias-plus|flow-bias-minus"}}, -1, "iae_0_1700", 6},
      {"t6.5/137/0.6", "Table 6.5",
       "ramp, fixed split 60/40, seed 137",
       "827.9", {827.9}, "table-6-5", {{"split.fixed", "0.6"}}, 137, "iae", 1},
      {"t6.5/137/0.7", "Table 6.5",
       "ramp, fixed split 70/30, seed 137",
       "822.0", {822.0}, "table-6-5", {{"split.fixed", "0.7"}}, 137, "iae", 1},
      {"t6.5/137/0.75", "Table 6.5",
       "ramp, fixed split 75/25, seed 137",
       "728.6", {728.6}, "table-6-5", {{"split.fixed", "0.75"}}, 137, "iae", 1},
      {"t6.5/137/0.8", "Table 6.5",
       "ramp, fixed split 80/20, seed 137",
       "762.6", {762.6}, "table-6-5", {{"split.fixed", "0.8"}}, 137, "iae", 1},
      {"t6.5/137/0.85", "Table 6.5",
       "ramp, fixed split 85/15, seed 137",
       "758.0", {758.0}, "table-6-5", {{"split.fixed", "0.85"}}, 137, "iae", 1},
      {"t6.5/747/0.6", "Table 6.5",
       "ramp, fixed split 60/40, seed 747",
       "556.7", {556.7}, "table-6-5", {{"split.fixed", "0.6"}}, 747, "iae", 1},
      {"t6.5/747/0.7", "Table 6.5",
       "ramp, fixed split 70/30, seed 747",
       "565.9", {565.9}, "table-6-5", {{"split.fixed", "0.7"}}, 747, "iae", 1},
      {"t6.5/747/0.75", "Table 6.5",
       "ramp, fixed split 75/25, seed 747",
       "563.2", {563.2}, "table-6-5", {{"split.fixed", "0.75"}}, 747, "iae", 1},
      {"t6.5/747/0.8", "Table 6.5",
       "ramp, fixed split 80/20, seed 747",
       "584.8", {584.8}, "table-6-5", {{"split.fixed", "0.8"}}, 747, "iae", 1},
      {"t6.5/747/0.85", "Table 6.5",
       "ramp, fixed split 85/15, seed 747",
       "604.8", {604.8}, "table-6-5", {{"split.fixed", "0.85"}}, 747, "iae", 1},
      {"t6.5/274/0.6", "Table 6.5",
       "ramp, fixed split 60/40, seed 274",
       "578.2", {578.2}, "table-6-5", {{"split.fixed", "0.6"}}, 274, "iae", 1},
      {"t6.5/274/0.7", "Table 6.5",
       "ramp, fixed split 70/30, seed 274",
       "591.8", {591.8}, "table-6-5", {{"split.fixed", "0.7"}}, 274, "iae", 1},
      {"t6.5/274/0.75", "Table 6.5",
       "ramp, fixed split 75/25, seed 274",
       "598.4", {598.4}, "table-6-5", {{"split.fixed", "0.75"}}, 274, "iae", 1},
      {"t6.5/274/0.8", "Table 6.5",
       "ramp, fixed split 80/20, seed 274",
       "617.8", {617.8}, "table-6-5", {{"split.fixed", "0.8"}}, 274, "iae", 1},
      {"t6.5/274/0.85", "Table 6.5",
       "ramp, fixed split 85/15, seed 274",
       "637.9", {637.9}, "table-6-5", {{"split.fixed", "0.85"}}, 274, "iae", 1},
      {"t6.5/3117/0.6", "Table 6.5",
       "ramp, fixed split 60/40, seed 3117",
       "560.2", {560.2}, "table-6-5", {{"split.fixed", "0.6"}}, 3117, "iae", 1},
      {"t6.5/3117/0.7", "Table 6.5",
       "ramp, fixed split 70/30, seed 3117",
       "564.8", {564.8}, "table-6-5", {{"split.fixed", "0.7"}}, 3117, "iae", 1},
      {"t6.5/3117/0.75", "Table 6.5",
       "ramp, fixed split 75/25, seed 3117",
       "573.5", {573.5}, "table-6-5", {{"split.fixed", "0.75"}}, 3117, "iae", 1},
      {"t6.5/3117/0.8", "Table 6.5",
       "ramp, fixed split 80/20, seed 3117",
       "587.4", {587.4}, "table-6-5", {{"split.fixed", "0.8"}}, 3117, "iae", 1},
      {"t6.5/3117/0.85", "Table 6.5",
       "ramp, fixed split 85/15, seed 3117",
       "620.0", {620.0}, "table-6-5", {{"split.fixed", "0.85"}}, 3117, "iae", 1},
      {"s6.7/fixed", "6.7 (text)",
       "ramp, base-case controller (set ratio 60/40)",
       "594.8", {594.8}, "section-6-7", {{"case", "fixed-60-40"}}, -1, "iae", 1},
      {"s6.7/computed", "6.7 (text)",
       "ramp, split calculated by the controller (midpoint target 5.0, filter 0.99 in the text)",
       "612.3", {612.3}, "section-6-7", {{"case", "computed"}}, -1, "iae", 1},
      {"t6.6/row1", "Table 6.6",
       "step, set point 7, midpoint target 5.0, K2 0.014, trigger 1, weights .33,.33,.33",
       "603.1", {603.1}, "table-6-6", {{"case", "row1"}}, -1, "iae", 1},
      {"t6.6/row2", "Table 6.6",
       "step, set point 7, midpoint target 4.0, K2 0.014, trigger 1, weights .25,.25,.5",
       "1744.1", {1744.1}, "table-6-6", {{"case", "row2"}}, -1, "iae", 1},
      {"t6.6/row3", "Table 6.6",
       "step, set point 7, midpoint target 5.0, K2 0.04, trigger 2, weights .1, .4, .5",
       "830.1", {830.1}, "table-6-6", {{"case", "row3"}}, -1, "iae", 1},
      {"t6.6/row4", "Table 6.6",
       "step, set point 7, midpoint target 5.0, K2 0.07, trigger 2, weights .1, .4, .5",
       "846.9", {846.9}, "table-6-6", {{"case", "row4"}}, -1, "iae", 1},
      {"t6.6/row5", "Table 6.6",
       "step, set point 5, midpoint target 3.5, K2 0.014, trigger 1, weights .33,.33,.33",
       "439.5", {439.5}, "table-6-6", {{"case", "row5"}}, -1, "iae", 1},
      {"t6.6/row6", "Table 6.6",
       "step, set point 5, midpoint target 3.5, K2 0.014, trigger 1, weights .1, .4, .5",
       "1688.2", {1688.2}, "table-6-6", {{"case", "row6"}}, -1, "iae", 1},
      {"t6.6/row7", "Table 6.6",
       "step, set point 5, midpoint target 3.5, K2 0.014, trigger 2, weights .1, .4, .5",
       "671.4", {671.4}, "table-6-6", {{"case", "row7"}}, -1, "iae", 1},
      {"t6.6/row8", "Table 6.6",
       "step, set point 5, midpoint target 3.5, K2 0.04, trigger 2, weights .1, .4, .5",
       "342.3", {342.3}, "table-6-6", {{"case", "row8"}}, -1, "iae", 1},
      {"t6.6/row9", "Table 6.6",
       "step, set point 5, midpoint target 3.5, K2 0.07, trigger 2, weights .1, .4, .5",
       "267.9", {267.9}, "table-6-6", {{"case", "row9"}}, -1, "iae", 1},
      {"s6.9/equal", "6.9 (text)",
       "ramp, set point 9, equal weights 0.33",
       "889.3", {889.3}, "section-6-9", {{"weights", "0.333333/0.333333/0.333333"}}, -1, "iae", 1},
      {"s6.9/weights", "6.9 (text)",
       "ramp, set point 9, weights 0.25, 0.25, 0.5",
       "882.6", {882.6}, "section-6-9", {{"weights", "0.25/0.25/0.5"}}, -1, "iae", 1},
  };
  // clang-format on
  return values;
}

const ThesisValue& FindThesisValue(const std::string& id) {
  for (const ThesisValue& v : ThesisValues()) {
    if (v.id == id) return v;
  }
  throw std::out_of_range("no thesis value '" + id + "' in app/thesis_values.cpp");
}

}  // namespace pmbc::reproduction
