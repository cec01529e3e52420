#include "magadcs/sim/rules.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"

namespace magadcs::sim {
namespace {

using Found = std::optional<RuleViolation>;

std::string num(double v) { return format_number(v, 6); }
std::string count(double n) { return format_number(std::ceil(n), 6); }

const std::vector<std::string> kDuration = {"duration_s", "duration_orbits"};

RuleViolation violation(std::vector<std::string> keys, std::string message) {
  return RuleViolation{std::move(keys), std::move(message)};
}

// The orbit and the run inside the field model's range, in space and time (else the run stops
// part-way with the model's error and no word of the orbit or the duration).
Found field_range(const Scenario& sc) {
  if (!sc.field.model || sc.field.dipole || sc.field.uniform_eci_T || sc.field.options.extrapolate) return {};
  const field::FieldModel& m = *sc.field.model;
  const orbit::Elements el = orbit::to_elements(sc.orbit0, sc.mu);
  const double r_apogee = el.a_m * (1.0 + el.e);
  if (r_apogee > m.max_radius_m())
    return violation({"orbit.elements", "orbit.state", "orbit.tle", "orbit"},
                     "the apogee radius " + num(r_apogee / 1e3) + " km (a " + num(el.a_m / 1e3) + " km, e " +
                         num(el.e) + ", perigee altitude " + num((el.a_m * (1.0 - el.e) - 6378137.0) / 1e3) +
                         " km) is beyond the range " + num(m.max_radius_m() / 1e3) + " km of field model " +
                         m.name() + ": lower e or a_km, or set field.extrapolate: true");
  const double end_year = sc.epoch.plus_seconds(sc.duration_s).decimal_year();
  if (!m.covers_year(end_year))
    return violation(kDuration, "the run ends in " + format_fixed(end_year, 4) + ", outside the span " +
                                    format_fixed(m.valid_from_year(), 4) + " to " +
                                    format_fixed(m.valid_to_year(), 4) + " of field model " + m.name() +
                                    ": shorten the run, or set field.extrapolate: true");
  return {};
}

// The work a run asks for against the bounds of scenario.hpp, and an RK4 step that cannot
// follow the orbit.
Found work(const Scenario& sc, double period, const std::string& period_key) {
  const std::string D = num(sc.duration_s);
  const double samples = sc.duration_s / sc.output_step_s;
  if (samples > kMaxHistorySamples) {
    std::vector<std::string> keys = {"output_step_s"};
    keys.insert(keys.end(), kDuration.begin(), kDuration.end());
    return violation(keys,
                     "a run of " + D + " s at an output step of " + num(sc.output_step_s) + " s asks for " +
                         count(samples) +
                         " history samples, more than the limit of 1e7: lengthen output_step_s or shorten "
                         "the run");
  }
  const double T = orbit::period_s(sc.orbit0, sc.mu);
  if (sc.integrator.method == Integrator::rk4) {
    const double h = sc.integrator.step_s;
    if (h > T / kMinRk4StepsPerOrbit)
      return violation({"integrator.step_s", "integrator"},
                       "an RK4 step of " + num(h) + " s cannot follow the orbit (period " + num(T) +
                           " s): at most period / 50 = " + num(T / kMinRk4StepsPerOrbit) +
                           " s (1 s is usual), or use method dopri5");
    if (sc.duration_s / h > kMaxIntegratorSteps)
      return violation({"integrator.step_s", "integrator"},
                       "a run of " + D + " s at an RK4 step of " + num(h) + " s asks for " +
                           count(sc.duration_s / h) +
                           " steps, more than the limit of 1e9: lengthen step_s or shorten the run");
  } else if (const double h = std::min(sc.integrator.max_step_s, T / 10.0);
             sc.duration_s / h > kMaxIntegratorSteps) {
    // the adaptive steps are at most max_step_s, and in practice below T / 10 for the orbit
    const bool by_max = sc.integrator.max_step_s < T / 10.0;
    std::vector<std::string> keys;
    if (by_max) keys.emplace_back("integrator.max_step_s");
    keys.insert(keys.end(), kDuration.begin(), kDuration.end());
    return violation(keys, "a run of " + D + " s asks for at least " + count(sc.duration_s / h) +
                               " steps of at most " + num(h) + " s (" +
                               (by_max ? "max_step_s" : "period / 10") + "), more than the limit of 1e9: " +
                               (by_max ? "lengthen max_step_s or " : "") + "shorten the run");
  }
  if (period > 0.0 && sc.duration_s / period > kMaxIntegratorSteps)
    return violation({period_key},
                     "a run of " + D + " s at a sample period of " + num(period) + " s asks for " +
                         count(sc.duration_s / period) +
                         " controller samples (each ends an integrator step), more than the limit of 1e9: "
                         "lengthen sample_period_s (0 for a continuous controller)");
  if (period > 0.0 && sc.integrator.method == Integrator::rk4 &&
      period < sc.integrator.step_s * (1.0 - 1e-12))
    return violation({period_key},
                     "the sample period " + num(period) +
                         " s is shorter than the RK4 step (integrator.step_s) " + num(sc.integrator.step_s) +
                         " s: every sample ends a step, so the step would silently be the period; set "
                         "integrator.step_s to at most " +
                         num(period) + " s");
  return {};
}

// The flight hardware against the flight computer's period: what is not ideal needs a sampled
// law, and its windows must fit the period.
Found hardware(const Scenario& sc, double period, const std::string& period_key) {
  const Hardware& hw = sc.hardware;
  const std::string give = "give " + period_key;
  if (hw.torquers) {
    const control::TorquerSpec& t = *hw.torquers;
    if (period > 0.0 && !(t.blanking_s < period))
      return violation({"hardware.torquers.blanking_s", "hardware.torquers"},
                       "the blanking window of " + num(t.blanking_s) +
                           " s is not shorter than the flight computer's period " + num(period) + " s (" +
                           period_key + "): the coils would never be on");
    if (period == 0.0 && !t.ideal())
      return violation(
          {"hardware.torquers"},
          "a time constant, PWM steps, blanking or a duty below 1 need a sampled flight computer: " + give);
  }
  if (hw.flight_field) {
    if (period == 0.0)
      return violation(
          {"hardware.flight_field"},
          "the flight software's field model is evaluated by a sampled flight computer: " + give);
    if (hw.flight_field->model) {
      const field::FieldModel& fm = *hw.flight_field->model;
      const std::string span =
          format_fixed(fm.valid_from_year(), 4) + " to " + format_fixed(fm.valid_to_year(), 4);
      if (const auto& y = hw.flight_field->frozen_year) {
        if (!fm.covers_year(*y))
          return violation({"hardware.flight_field.year"},
                           format_fixed(*y, 4) + " is outside the span " + span + " of " + fm.name());
      } else {
        const double y0 = sc.epoch.decimal_year(), y1 = sc.epoch.plus_seconds(sc.duration_s).decimal_year();
        if (!fm.covers_year(y0) || !fm.covers_year(y1))
          return violation(
              {"hardware.flight_field.model", "hardware.flight_field"},
              fm.name() + " covers " + span + ", not the run's " + format_fixed(y0, 4) + " to " +
                  format_fixed(y1, 4) +
                  ": give its year (hardware.flight_field.year: an old epoch's coefficients, frozen)");
      }
    }
  }
  if (hw.magnetometer) {
    const control::MagnetometerSpec& m = *hw.magnetometer;
    if (period == 0.0 && !m.ideal())
      return violation({"hardware.magnetometer"},
                       "a magnetometer that is not ideal is read by a sampled flight computer: " + give);
    if (period > 0.0 && m.sample_period_s > period * (1.0 + 1e-12))
      return violation({"hardware.magnetometer.sample_period_s", "hardware.magnetometer"},
                       num(m.sample_period_s) + " s is longer than the flight computer's period " +
                           num(period) + " s (" + period_key + "): it could not give a reading every cycle");
  }
  if (hw.dipole_estimator && period == 0.0)
    return violation({"hardware.dipole_estimator"},
                     "the residual dipole's estimator runs on a sampled flight computer: " + give);
  if (!hw.estimator) {
    const char* sensor = hw.gyro ? "gyro" : hw.sun_sensors ? "sun_sensors" : hw.camera ? "camera" : nullptr;
    if (sensor != nullptr)
      return violation(
          {std::string("hardware.") + sensor},
          "is read by the attitude filter: give hardware.estimator (without one the law is given "
          "the true attitude and rate)");
  } else {
    if (period == 0.0)
      return violation({"hardware.estimator"},
                       "the attitude filter runs on a sampled flight computer: " + give);
    if (hw.gyro && std::abs(hw.gyro->sample_period_s - period) > 1e-9 * period)
      return violation({"hardware.gyro.sample_period_s", "hardware.gyro"},
                       num(hw.gyro->sample_period_s) + " s differs from the flight computer's period " +
                           num(period) + " s (" + period_key + "): the filter reads the gyro once a cycle");
  }
  return {};
}

}  // namespace

std::optional<RuleViolation> first_violation(const Scenario& sc, double period_s,
                                             const std::string& period_key) {
  const Environment& env = sc.environment;
  if ((env.atmosphere != AtmosphereModel::none || env.srp) && sc.spacecraft.plates.empty())
    return violation(
        {"environment"},
        "drag and solar radiation pressure act on the spacecraft's surface: give spacecraft.surface");
  if (sc.orbit_propagation == OrbitPropagation::kepler && sc.j2)
    return violation({"orbit.propagation"}, "kepler is two-body motion and cannot include J2 (orbit.j2)");
  if (Found f = work(sc, period_s, period_key)) return f;
  if (Found f = field_range(sc)) return f;
  return hardware(sc, period_s, period_key);
}

void check_rules(const Scenario& sc, double period_s, const std::string& period_key) {
  if (const auto v = first_violation(sc, period_s, period_key))
    throw Error("scenario: " + v->keys.front() + ": " + v->message);
}

}  // namespace magadcs::sim
