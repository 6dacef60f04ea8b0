// datasets_drive_friction -o DIR [--truth DIR] [--force]: the reference simulator of the friction-benchmark
// dataset (datasets/examples/drive_friction*.csv, truth datasets/truth/drive_friction.truth.json).
//
// A prismatic electro-mechanical positioning drive of the form of the EMPS benchmark (one moving
// mass on a linear axis, position loop closed by a digital controller writing a held voltage):
//
//   M q'' = N u(t) - Fv q' - Fc(q') - F0 + d(t)                                             (1)
//   Fc(v) = Fc+ tanh(v / v_t)  for v >= 0,   Fc- tanh(v / v_t)  for v < 0,   v_t = 1e-5 m/s (2)
//
// u the voltage command [V] held over each controller period (zero-order hold), N the drive gain
// [N/V], F0 a constant force offset, d an unmodelled force disturbance (AR(1) noise, 20 Hz
// bandwidth, held per period). The inverse model this data is meant for (the benchmark's) is
// tau = N u = M q'' + Fv q' + Fc sign(q') + F0.
//
// Written apart from hydroid's friction code on purpose (different law of the sign: tanh at 1e-5
// m/s; own integrator: fixed-step RK4 at <= 0.05 ms, the slope Fc/v_t = 2e6 N s/m gives
// lambda h = -1.05 at M = 95 kg, inside RK4's stability region). Controller: PD on the quantised
// encoder with a filtered difference velocity, velocity/acceleration feed-forward, +-10 V
// saturation, running at jittered instants t_k (nominal 1 ms, 0.5 % rms jitter). Recorded per
// period: t_k, the encoder position y_k (1 um quantisation) and the voltage u_k written at t_k,
// plus the reference r_k. No velocity, acceleration or force is written.
//
// Byte-reproducible: own seeded generator (splitmix64 + Box-Muller, no std distributions whose
// algorithms differ between libraries), fixed printf formats, no time stamps.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Truth (benchmark order of magnitude: EMPS, Janot et al. 2019).
constexpr double kMass = 95.1;               // M [kg]
constexpr double kViscous = 203.5;           // Fv [N s/m]
constexpr double kCoulombPositive = 20.4;    // Fc+ [N]
constexpr double kCoulombNegative = 18.6;    // Fc- [N]
constexpr double kOffset = -3.4;             // F0 [N]
constexpr double kGain = 35.15;              // N [N/V]
constexpr double kSignVelocity = 1e-5;       // v_t [m/s], eq. (2)
constexpr double kDisturbanceRms = 0.5;      // rms of d [N]
constexpr double kDisturbanceBandwidth = 20.0;  // [Hz], AR(1) pole
// Sampling and sensors.
constexpr double kPeriod = 1e-3;             // nominal controller period [s]
constexpr double kJitter = 0.005;            // rms relative jitter of the period
constexpr double kEncoderStep = 1e-6;        // [m]
constexpr double kMaxStep = 0.05e-3;         // RK4 step bound [s]
constexpr double kVoltageLimit = 10.0;       // [V]
// Controller (8 Hz position loop on the nominal mass; feed-forward on 90 % of the truth).
constexpr double kKp = 6757.0;               // [V/m]
constexpr double kKd = 189.0;                // [V s/m]
constexpr double kVelocityFilter = 3e-3;     // time constant of the difference velocity [s]
constexpr double kFeedForwardShare = 0.9;

struct Random {
  std::uint64_t state;
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0; }
  double normal() {  // Box-Muller, one value per call
    const double kTwoPi = 6.283185307179586;
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(kTwoPi * uniform());
  }
};

/// One minimum-jerk move of the reference: from `to` of the previous move to `to` in `duration`,
/// then at rest for `dwell`.
struct Move {
  double to, duration, dwell;
};

struct Reference {
  double r, v, a;
};

Reference reference_at(const std::vector<Move>& moves, double t) {
  double from = 0.0, start = 0.0;
  for (const Move& m : moves) {
    if (t < start + m.duration) {
      const double s = (t - start) / m.duration, d = m.to - from, T = m.duration;
      // x = from + d (10 s^3 - 15 s^4 + 6 s^5)
      return {from + d * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), d / T * 30.0 * s * s * (1.0 - s) * (1.0 - s),
              d / (T * T) * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)};
    }
    start += m.duration;
    if (t < start + m.dwell) return {m.to, 0.0, 0.0};
    start += m.dwell;
    from = m.to;
  }
  return {from, 0.0, 0.0};
}

double total_time(const std::vector<Move>& moves) {
  double t = 0.0;
  for (const Move& m : moves) t += m.duration + m.dwell;
  return t;
}

double coulomb(double v) { return (v >= 0.0 ? kCoulombPositive : kCoulombNegative) * std::tanh(v / kSignVelocity); }

/// Eq. (1): (q, v)' for held force input `force` = N u + d.
void derivative(const double x[2], double force, double dx[2]) {
  dx[0] = x[1];
  dx[1] = (force - kViscous * x[1] - coulomb(x[1]) - kOffset) / kMass;
}

void rk4(double x[2], double force, double h) {
  double k1[2], k2[2], k3[2], k4[2], y[2];
  derivative(x, force, k1);
  for (int i = 0; i < 2; ++i) y[i] = x[i] + 0.5 * h * k1[i];
  derivative(y, force, k2);
  for (int i = 0; i < 2; ++i) y[i] = x[i] + 0.5 * h * k2[i];
  derivative(y, force, k3);
  for (int i = 0; i < 2; ++i) y[i] = x[i] + h * k3[i];
  derivative(y, force, k4);
  for (int i = 0; i < 2; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

struct Record {
  std::string name, description;
  std::uint64_t seed;
  std::vector<Move> moves;
};

struct Stats {
  std::size_t samples = 0;
  double force_rms = 0.0, disturbance_rms = 0.0, max_speed = 0.0, period_rms_jitter = 0.0;
  double min_period = 1.0, max_period = 0.0;
};

Stats simulate(const Record& rec, const fs::path& csv) {
  Random rng{rec.seed};
  Stats st;
  std::FILE* out = std::fopen(csv.string().c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + csv.string());
  std::fprintf(out, "# hydroid friction-benchmark dataset %s (reference simulator tests/datasets/drive_friction_tool.cc)\n",
               rec.name.c_str());
  std::fprintf(out, "# t: sample instants (jittered), y: encoder position, vir: voltage command held until the next row, "
                    "r: position reference. Truth in datasets/truth/drive_friction.truth.json\n");
  std::fprintf(out, "t,y,vir,r\n");
  const double alpha = std::exp(-2.0 * M_PI * kDisturbanceBandwidth * kPeriod);
  double x[2] = {0.0, 0.0};
  double t = 0.0, y_previous = 0.0, velocity_estimate = 0.0, disturbance = 0.0;
  const double end = total_time(rec.moves);
  double sum_force2 = 0.0, sum_d2 = 0.0, sum_jitter2 = 0.0;
  while (t < end) {
    const double y = std::round(x[0] / kEncoderStep) * kEncoderStep;
    const Reference ref = reference_at(rec.moves, t);
    // Period of this cycle (real-time loop jitter), clipped at 4 sigma.
    const double jitter = std::max(-4.0, std::min(4.0, rng.normal()));
    const double period = kPeriod * (1.0 + kJitter * jitter);
    // Difference velocity over the nominal period (what the controller assumes), first-order filtered.
    const double raw_velocity = st.samples == 0 ? 0.0 : (y - y_previous) / kPeriod;
    velocity_estimate += kPeriod / (kVelocityFilter + kPeriod) * (raw_velocity - velocity_estimate);
    const double feed_forward = kFeedForwardShare * (kMass * ref.a + kViscous * ref.v) / kGain;
    double u = kKp * (ref.r - y) + kKd * (ref.v - velocity_estimate) + feed_forward;
    u = std::max(-kVoltageLimit, std::min(kVoltageLimit, u));
    std::fprintf(out, "%.7f,%.6f,%.6f,%.6f\n", t, y, u, ref.r);
    disturbance = alpha * disturbance + std::sqrt(1.0 - alpha * alpha) * kDisturbanceRms * rng.normal();
    const int steps = static_cast<int>(std::ceil(period / kMaxStep - 1e-9));
    for (int s = 0; s < steps; ++s) rk4(x, kGain * u + disturbance, period / steps);
    st.max_speed = std::max(st.max_speed, std::abs(x[1]));
    sum_force2 += (kGain * u) * (kGain * u);
    sum_d2 += disturbance * disturbance;
    sum_jitter2 += (period / kPeriod - 1.0) * (period / kPeriod - 1.0);
    st.min_period = std::min(st.min_period, period);
    st.max_period = std::max(st.max_period, period);
    y_previous = y;
    t += period;
    ++st.samples;
  }
  std::fclose(out);
  const double n = static_cast<double>(st.samples);
  st.force_rms = std::sqrt(sum_force2 / n);
  st.disturbance_rms = std::sqrt(sum_d2 / n);
  st.period_rms_jitter = std::sqrt(sum_jitter2 / n);
  return st;
}

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

nlohmann::ordered_json sidecar(const Record& rec, const Stats& st) {
  nlohmann::ordered_json j;
  j["description"] = rec.description + " Position-controlled prismatic drive, EMPS benchmark form: " +
                     std::to_string(st.samples) + " samples at a nominal 1 kHz, max speed " + fixed(st.max_speed, 3) +
                     " m/s.";
  j["rig"] = "simulated: drive_friction reference (tests/datasets/drive_friction_tool.cc)";
  j["reference"] = "Janot, Gautier, Brunot: Data set and reference models of EMPS (2019), benchmark form only";
  j["notes"] = "Clock: the controller runs at jittered instants, period 1 ms with " +
               fixed(100.0 * st.period_rms_jitter, 3) + " % rms jitter (min " + fixed(1e3 * st.min_period, 4) +
               " ms, max " + fixed(1e3 * st.max_period, 4) + " ms); t is the true instant. vir is held (ZOH) from its row "
               "to the next. Encoder y quantised to 1 um. An unmodelled force disturbance of " +
               fixed(st.disturbance_rms, 3) + " N rms (20 Hz bandwidth) acts on the mass; rms of tau = N vir is " +
               fixed(st.force_rms, 3) + " N, so an exact inverse model leaves a relative error of about " +
               fixed(100.0 * st.disturbance_rms / st.force_rms, 2) + " %. Truth in datasets/truth/drive_friction.truth.json.";
  j["units"] = {{"t", "s"}, {"y", "m"}, {"vir", "V"}, {"r", "m"}};
  j["noise"] = {{"y", kEncoderStep / std::sqrt(12.0)}};
  j["resample"] = {{"tolerance", 0.05}};
  const nlohmann::ordered_json filter = {{"type", "butterworth"}, {"order", 4}, {"cutoff", 30.0}};
  j["derive"] = nlohmann::ordered_json::array(
      {{{"name", "F"}, {"gain", {{"of", "vir"}, {"factor", kGain}, {"offset", 0.0}}}, {"unit", "N"}},
       {{"name", "v"}, {"derivative", {{"of", "y"}, {"order", 1}}}, {"filter", filter}},
       {{"name", "a"}, {"derivative", {{"of", "y"}, {"order", 2}}}, {"filter", filter}}});
  j["decimate"] = 10;
  return j;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

int main(int argc, char** argv) {
  std::string directory, truth_directory;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "-o" || a == "--output") && i + 1 < argc)
      directory = argv[++i];
    else if (a == "--truth" && i + 1 < argc)
      truth_directory = argv[++i];
    else if (a == "--force")
      force = true;
    else {
      std::cerr << "usage: datasets_drive_friction -o DIR [--truth DIR] [--force]\n";
      return 2;
    }
  }
  if (directory.empty()) {
    std::cerr << "usage: datasets_drive_friction -o DIR [--truth DIR] [--force]\n";
    return 2;
  }
  try {
    const fs::path dir(directory), truth_dir(truth_directory.empty() ? directory : truth_directory);
    fs::create_directories(dir);
    fs::create_directories(truth_dir);
    // Estimation: back-and-forth moves of 2.8-21 cm/s peak speed and 0.06-1.1 m/s^2 peak acceleration.
    const Record estimation{"drive_friction",
                            "Estimation record: 14 back-and-forth minimum-jerk moves over 0-0.2 m.",
                            1301,
                            {{0.20, 2.0, 0.3}, {0.05, 1.6, 0.2}, {0.11, 0.6, 0.2}, {0.02, 0.8, 0.3},
                             {0.06, 1.5, 0.2}, {0.03, 1.2, 0.3}, {0.15, 1.2, 0.2}, {0.08, 2.0, 0.2},
                             {0.18, 0.9, 0.3}, {0.00, 1.8, 0.2}, {0.03, 2.0, 0.2}, {0.12, 0.7, 0.2},
                             {0.04, 1.0, 0.2}, {0.00, 1.5, 0.3}}};
    const Record validation{"drive_friction_validation",
                            "Validation record: 9 moves of other distances and durations over 0-0.2 m.",
                            1302,
                            {{0.10, 1.0, 0.3}, {0.02, 1.4, 0.2}, {0.19, 1.7, 0.3}, {0.13, 0.5, 0.2},
                             {0.16, 1.8, 0.2}, {0.05, 1.1, 0.3}, {0.09, 0.8, 0.2}, {0.01, 1.3, 0.2},
                             {0.00, 1.0, 0.3}}};
    std::vector<std::pair<Record, Stats>> done;
    for (const Record* rec : {&estimation, &validation}) {
      const fs::path csv = dir / (rec->name + ".csv");
      if (fs::exists(csv) && !force) throw std::runtime_error(csv.string() + " exists (use --force)");
      const Stats st = simulate(*rec, csv);
      write_text(dir / (rec->name + ".json"), sidecar(*rec, st).dump(2) + "\n");
      std::cout << "generated " << rec->name << ": " << st.samples << " samples, max speed " << st.max_speed
                << " m/s, rms tau " << st.force_rms << " N\n";
      done.emplace_back(*rec, st);
    }
    nlohmann::ordered_json truth;
    truth["description"] = "Truth of the drive_friction datasets (no fit reads this file): eq. (1)-(2) of "
                           "tests/datasets/drive_friction_tool.cc";
    truth["moving_mass"] = kMass;
    truth["viscous_coefficient"] = kViscous;
    truth["coulomb_force_positive"] = kCoulombPositive;
    truth["coulomb_force_negative"] = kCoulombNegative;
    truth["force_offset"] = kOffset;
    truth["drive_gain"] = kGain;
    truth["sign_velocity"] = kSignVelocity;
    truth["disturbance_rms"] = kDisturbanceRms;
    truth["encoder_step"] = kEncoderStep;
    truth["period_jitter"] = kJitter;
    for (const auto& [rec, st] : done)
      truth["records"][rec.name] = {{"seed", rec.seed}, {"samples", st.samples}, {"force_rms", st.force_rms},
                                    {"disturbance_rms", st.disturbance_rms}};
    write_text(truth_dir / "drive_friction.truth.json", truth.dump(2) + "\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
