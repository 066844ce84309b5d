#pragma once
// Stop at rest (output.stop_at_rest): a solver ends before output.end_time once its own rest
// criterion has held for output.rest_hold_time (the DEM: kinetic energy below
// rest_energy_fraction of its peak and no particle faster than rest_speed; the SH: no cell
// faster than rest_speed). Checked at the output records, so the last record is the state at
// the stop and every record stays on the output grid.
namespace cf {

// The time since which the criterion has held (< 0: it does not hold).
struct RestHold {
  double since = -1.0;
};

// Updates the hold with the criterion at time t; true once it has held for `hold` seconds
// (half a microsecond of slack for the record times, which are whole steps).
inline bool held(RestHold& h, bool at_rest, double t, double hold) {
  if (!at_rest) {
    h.since = -1.0;
    return false;
  }
  if (h.since < 0.0) h.since = t;
  return t - h.since >= hold - 5e-7;
}

}  // namespace cf
