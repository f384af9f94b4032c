// Locating a switching event inside an integration step: the time at which
// an event function of the integrated state crosses zero, by the Illinois
// variant of regula falsi (Dowell and Jarratt, BIT 11, 1971) safeguarded by
// bisection, to a bracket no wider than the tolerance.
#pragma once

#include <cmath>

namespace barsim {

/// The crossing of f inside [before, after], given f(before) < 0 <= f(after)
/// ("not yet" and "happened"). Returns the "happened" end of the final
/// bracket, whose width is at most `tolerance` (or f is exactly 0 there).
template <typename F>
double locate_crossing(F&& f, double before, double f_before, double after, double f_after, double tolerance) {
  constexpr int kMaxIterations = 200;
  int kept = 0;  // > 0: "after" was kept last time, < 0: "before"
  double width = after - before;
  for (int iteration = 0; iteration < kMaxIterations && after - before > tolerance; ++iteration) {
    double t = (f_after * before - f_before * after) / (f_after - f_before);
    // Bisect when regula falsi leaves the bracket or stalls (halving too slowly).
    if (!(t > before && t < after) || (iteration % 4 == 3 && after - before > 0.5 * width)) {
      t = 0.5 * (before + after);
      width = after - before;
    }
    const double f_t = f(t);
    if (f_t >= 0.0) {
      after = t;
      f_after = f_t;
      if (f_t == 0.0) break;
      if (kept < 0) f_before *= 0.5;  // Illinois: the retained end's value is halved
      kept = -1;
    } else {
      before = t;
      f_before = f_t;
      if (kept > 0) f_after *= 0.5;
      kept = 1;
    }
  }
  return after;
}

}  // namespace barsim
