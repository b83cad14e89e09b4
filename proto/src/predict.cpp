#include "fourpop/api/predict.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "fourpop/api/coag_columns.hpp"
#include "fourpop/api/convert.hpp"
#include "fourpop/error.hpp"

namespace fourpop::api {
namespace {

std::string velocity_text(double v) {
  std::ostringstream s;
  s << v << " m/s";
  return s.str();
}

// "10.5 m/s (job J)", or "10.5 m/s" for a record of a local run, which has no job id.
std::string point_text(const v1::Outcome& o) {
  return velocity_text(o.spec().velocity_mps()) +
         (o.job_id().empty() ? std::string() : " (job " + o.job_id() + ")");
}

// The coagulation table's outcome quantities of one outcome, or of the interpolation between
// two at weight w (0 = lo, 1 = hi); a quantity absent at either point is left out.
void add_quantities(v1::PredictOutcomeResponse& out, const v1::Outcome& lo, const v1::Outcome* hi,
                    double w) {
  for (const CoagColumn& column : coag_columns()) {
    if (!column.result) continue;
    const CellValue a = column.get(lo);
    const double* qa = std::get_if<double>(&a);
    if (!qa) continue;
    double value = *qa;
    if (hi) {
      const CellValue b = column.get(*hi);
      const double* qb = std::get_if<double>(&b);
      if (!qb) continue;
      value = *qa + (*qb - *qa) * w;
    }
    v1::PredictedQuantity* q = out.add_predicted();
    q->set_name(column.name);
    q->set_value(value);
  }
}

}  // namespace

std::string spec_identity_without_velocity(CollisionSpec spec) {
  spec.velocity_mps = 0;
  spec.end_time_s.reset();
  spec.numerics.threads = 0;
  return canonical_spec_json(spec);
}

v1::PredictOutcomeResponse predict_outcome(const CollisionSpec& spec,
                                           std::span<const v1::Outcome> outcomes,
                                           double max_log_velocity_distance) {
  if (!(max_log_velocity_distance >= 0 && max_log_velocity_distance <= 1))
    throw SpecError("max_log_velocity_distance",
                    "must lie in [0, 1] (|ln(v / v_nearest)|; 0.18 is 20 % in velocity)");
  const double v = spec.velocity_mps;
  const std::string identity = spec_identity_without_velocity(spec);
  // The candidates: settled, same identity, sorted by velocity, the latest first among equals.
  std::vector<const v1::Outcome*> candidates;
  for (const v1::Outcome& o : outcomes) {
    if (!o.settled()) continue;
    try {
      if (spec_identity_without_velocity(from_proto(o.spec())) != identity) continue;
    } catch (const SpecError&) {
      continue;  // a record this version cannot read as a spec is not comparable
    }
    candidates.push_back(&o);
  }
  std::sort(candidates.begin(), candidates.end(), [](const v1::Outcome* a, const v1::Outcome* b) {
    if (a->spec().velocity_mps() != b->spec().velocity_mps())
      return a->spec().velocity_mps() < b->spec().velocity_mps();
    return a->provenance().created_at() > b->provenance().created_at();
  });

  v1::PredictOutcomeResponse out;
  if (candidates.empty()) {
    out.set_reach(v1::PREDICTION_OUT_OF_REACH);
    out.set_reason(
        "no settled outcome of a spec equal to this one but for its velocity (radii, filling "
        "factors, spins, impact parameter, lattice spacing, material and numerics must all "
        "match); simulate it, or a sweep over velocity at these parameters");
    return out;
  }
  const v1::Outcome* lo = nullptr;  // the fastest below v
  const v1::Outcome* hi = nullptr;  // the slowest above v
  for (const v1::Outcome* o : candidates) {
    const double vo = o->spec().velocity_mps();
    if (vo == v) {
      out.set_reach(v1::PREDICTION_EXACT);
      out.set_reason("simulated: the stored outcome at " + point_text(*o));
      *out.add_nearest() = *o;
      add_quantities(out, *o, nullptr, 0);
      return out;
    }
    if (vo < v && (!lo || vo > lo->spec().velocity_mps())) lo = o;
    if (vo > v && !hi) hi = o;
  }
  const auto log_distance = [v](const v1::Outcome* o) {
    return std::abs(std::log(v / o->spec().velocity_mps()));
  };
  if (lo && hi) {
    const double vlo = lo->spec().velocity_mps(), vhi = hi->spec().velocity_mps();
    out.set_reach(v1::PREDICTION_BRACKETED);
    out.set_log_velocity_distance(std::min(log_distance(lo), log_distance(hi)));
    std::string reason =
        "interpolated in ln v between " + point_text(*lo) + " and " + point_text(*hi);
    if (lo->classification().broad() != hi->classification().broad())
      reason += "; they differ in class (" + v1::BroadClass_Name(lo->classification().broad()) +
                ", " + v1::BroadClass_Name(hi->classification().broad()) +
                "): a transition lies between them, and the interpolation does not locate it";
    out.set_reason(reason);
    *out.add_nearest() = *lo;
    *out.add_nearest() = *hi;
    add_quantities(out, *lo, hi, std::log(v / vlo) / std::log(vhi / vlo));
    return out;
  }
  const v1::Outcome* nearest = lo ? lo : hi;
  const double distance = log_distance(nearest);
  out.set_log_velocity_distance(distance);
  *out.add_nearest() = *nearest;
  const std::string where = std::string(lo ? "above the fastest" : "below the slowest") +
                            " simulated velocity, " + point_text(*nearest);
  if (distance > max_log_velocity_distance) {
    out.set_reach(v1::PREDICTION_OUT_OF_REACH);
    std::ostringstream reason;
    reason << where << ", by |ln(v/v_nearest)| = " << distance << ", beyond the reach "
           << max_log_velocity_distance;
    out.set_reason(reason.str());
    return out;
  }
  out.set_reach(v1::PREDICTION_EXTRAPOLATED);
  out.set_reason(where + ": its values, not extended by any trend");
  add_quantities(out, *nearest, nullptr, 0);
  return out;
}

}  // namespace fourpop::api
