#include "cont/codim2/lpc_sweep.hpp"

#include "cont/codim2/lpc_from_gh.hpp"

namespace cont {

Curve as_curve(const LpcCurve& lpc) {
  Curve c;
  c.id = lpc.id;
  c.type = PointType::LPC;
  c.from = lpc.from;
  c.complete = lpc.complete;
  c.stop_reason = lpc.stop_reason;
  for (const LpcCurvePoint& p : lpc.points) {
    CurvePoint q;
    q.pa = p.pa;
    q.pb = p.pb;
    q.u = p.orbit.U.size() > 0 ? Vec(p.orbit.U.col(0)) : Vec(0.5 * (p.min + p.max));
    q.arclength = p.arclength;
    q.label = p.label;
    q.data.period = p.period;
    q.data.omega = 2.0 * M_PI / p.period;
    q.data.min = p.min;
    q.data.max = p.max;
    c.points.push_back(std::move(q));
  }
  for (const LpcCurve::End& e : lpc.ends) {
    CurveSpecialPoint sp;
    sp.type = PointType::EP;
    sp.label = e.label;
    sp.row = e.row;
    sp.point = c.points[e.row];
    sp.note = e.note;
    c.special.push_back(std::move(sp));
  }
  return c;
}

std::vector<Curve> lpc_curves_from_gh(std::shared_ptr<const System> sys, const Vec& params,
                                      int pa, int pb, const std::vector<Curve>& hopf_curves,
                                      const po::PeriodicSettings& ps, const LpcCurveSettings& cs,
                                      Labeler& labels,
                                      const std::function<void(const std::string&)>& note,
                                      const std::function<bool()>& interrupted) {
  std::vector<Curve> out;
  LpcCurveSettings with_gh = cs;
  for (const Curve& h : hopf_curves)
    for (const CurveSpecialPoint& gh : h.special)
      if (h.type == PointType::HB && gh.type == PointType::GH)
        with_gh.generalised_hopf_points.emplace_back(gh.point.pa, gh.point.pb);
  for (const Curve& h : hopf_curves) {
    if (h.type != PointType::HB) continue;
    for (const CurveSpecialPoint& gh : h.special) {
      if (gh.type != PointType::GH) continue;
      if (interrupted && interrupted()) return out;
      double pb_value = 0.0;
      std::string why;
      const auto lpc = lpc_near_generalised_hopf(sys, params, pa, pb, h, gh, ps, pb_value, &why);
      if (!lpc) {
        if (note) note(gh.label + ": no LPC curve: " + why);
        continue;
      }
      Vec par = params;
      par[pb] = pb_value;
      LpcCurveObserver observer;
      observer.interrupted = interrupted;  // a stop request ends the curve at its next point
      LpcCurve c = follow_lpc_curve(sys, par, pa, pb, *lpc, with_gh, labels, observer);
      if (c.points.empty()) {
        if (note) note(gh.label + ": no LPC curve: " + c.stop_reason);
        continue;
      }
      c.from = {gh.label};
      out.push_back(as_curve(c));
    }
  }
  return out;
}

}  // namespace cont
