// What a sampled time history settled to: an equilibrium, a periodic orbit (with its period and
// extremes), or not yet (growing, decaying or irregular).
//
//   const cont::Settled s = cont::settle(traj.t, traj.component(0));
//   if (s.kind == cont::SettleKind::periodic) fmt::print("T = {}, max = {}\n", s.period, s.max);
//
// Method, for one scalar x(t_k):
//  1. Equilibrium when the range of x over the tail (the last `tail_fraction` of the record) is at
//     most max(equilibrium_tolerance·max(|mean|, range of the whole record), absolute_tolerance).
//  2. Otherwise the level m = the mean over the tail, then the mean over the last whole cycle
//     (the one least biased by a remaining trend); the upward crossings of m (with a hysteresis of
//     `hysteresis`·half the tail range, so that noise around m does not count) are located by a
//     cubic through the four samples around each one (error O(dt⁴)). The period is the time
//     between crossings; a waveform crossing its mean upwards g > 1 times per period
//     (g ≤ max_crossings_per_period) is recognised by grouping g successive intervals: the
//     smallest g that makes the cycles repeat.
//  3. Over the last `cycles` whole periods (at least `min_cycles`): the peak-to-peak amplitude of
//     each period and its length; extremes are refined by the stationary point of the quartic
//     through the five samples around the largest / smallest sample (error O(dt⁵) for smooth
//     signals: 1e-8 relative at 70 samples per period). The spread (max − min)/mean of periods
//     and of amplitudes over those cycles is the convergence measure; both ≤ `cycle_tolerance`
//     → periodic. Else transient: growing if the last period's amplitude exceeds the first's,
//     decaying if it is below, irregular if the amplitude holds but the period does not.
//  4. Too few crossings for `min_cycles` periods: transient, growing or decaying by comparing the
//     range of the last tail with that of the one before.
// Samples need not be uniform but must be increasing in t.
#pragma once
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace cont {

enum class SettleKind { equilibrium, periodic, transient };
/// For a transient: which way it was going at the end of the record.
enum class Trend { none, growing, decaying, irregular };

std::string_view to_string(SettleKind k);
std::string_view to_string(Trend t);

struct SettleOptions {
  /// Equilibrium: tail range ≤ equilibrium_tolerance · reference scale (step 1 above).
  double equilibrium_tolerance = 1e-6;
  /// Variations at or below this are equilibrium whatever the scale (set it to a few times the
  /// integrator's atol: smaller oscillations are integration noise).
  double absolute_tolerance = 1e-12;
  /// Periodic: spread of the period and of the amplitude over the compared cycles ≤ this.
  double cycle_tolerance = 1e-3;
  int cycles = 5;       ///< whole periods compared and used for min/max (the last ones)
  int min_cycles = 3;   ///< fewer whole periods than this in the record: transient
  double tail_fraction = 0.25;  ///< part of the record used for the equilibrium test and first mean
  int max_crossings_per_period = 4;
  double hysteresis = 0.05;  ///< of half the tail range
};

struct Settled {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  SettleKind kind = SettleKind::transient;
  Trend trend = Trend::none;
  double period = nan;  ///< periodic: mean period over the cycles used; transient: estimate or NaN
  /// Over the cycles used (periodic or transient with cycles), else over the tail.
  double min = nan, max = nan;
  double mean = nan;    ///< time average over the same window
  int cycles = 0;       ///< whole periods used
  int crossings_per_period = 0;   ///< upward mean crossings per period (1 for a simple oscillation)
  double period_change = nan;     ///< spread (max − min)/mean of the period over the cycles used
  double amplitude_change = nan;  ///< same for the peak-to-peak amplitude
  double t_from = nan, t_to = nan;  ///< the window the extremes come from
};

/// Analyses one sampled scalar history; t and x of equal length.
Settled settle(std::span<const double> t, std::span<const double> x, const SettleOptions& opt = {});

/// One verdict for several histories of the same run (the states of a system): equilibrium if all
/// are; else periodic if every non-equilibrium one is (period: the largest of their periods, which
/// the others divide — a quadratic coupling oscillates at twice the frequency); else transient,
/// growing if any grows, else irregular if any is, else decaying. min/max/mean are NaN.
Settled combine(const std::vector<Settled>& parts);

}  // namespace cont
