#pragma once
// Linearised servo-actuator relations of the paper's Appendix (Plummer 2008, eqs. (17), (A1)-(A38)),
// used for frequency-domain identification: valve V(s), mechanical compliance G(s) and F(s),
// linearised oil column (Kh, Ch) and the control-signal-to-displacement response H(s).
//
//                 Km, Cm              (massless piston)         Kp, Cp
//   ground ---/\/\/--||--- cylinder body ==[ piston ]== rod ---/\/\/--||--- table (mass Mt)
//             mount (ym)               yc = ya - ym (29)        pushrod (yp)      yt
//
//   Positive directions: all displacements in the direction the piston extends. f is the force
//   the actuator transmits to the table (= hydraulic force A·(p1 - p2), piston mass neglected).
//     (A1)  Mt s^2 yt = f           (A2) (Cm s + Km) ym = -f       (A3) (Cp s + Kp) yp = -f
//     (A4)  yt = ya + yp            (A5) yt = ym + yc + yp
//     (A29) yc = (1/(Mt s^2) + 1/(Cm s + Km) + 1/(Cp s + Kp)) f
//   Valve:       x = V(s) u,  V(s) = e^{-sD} / (s^2/wnv^2 + 2 zeta_v s/wnv + 1)            (16)-(17)
//   Oil column:  q/A = s yc + (s/Kh + 1/Ch) f,  Kh = 2 B A^2 / V,  Ch = A^2/(Cl + Cb/(2 sqrt(dP)))
//                                                                                 (A20)-(A24)
//   Valve flow:  q = Kv sqrt((Ps - Pr)/2) x                                        (A25)-(A26)
//   Actuator:    yc = g V(s)/s u - (d + e/s) F(s) yc,  g = Kv/A sqrt((Ps-Pr)/2), d = 1/Kh, e = 1/Ch
//                                                                                 (A27)-(A33)
//
// Corrections to the extracted text (derived here and tested in tests/frequency/linear_model_test):
//  * (A21)/(A24): the slope of Cb·phi(dp), phi(p) = sgn(p) sqrt(|p|) (eq. 3), at the nominal
//    differential dP > 0 is d/dp [Cb sqrt(p)] = Cb / (2 sqrt(dP)). The extracted text reads
//    "Cb/(2 dP)": the square root was lost in extraction (the units only agree with the root:
//    Cb [m^3/(s Pa^0.5)] / sqrt(Pa) = m^3/(s Pa) like Cl).
//  * (A32), (A35), (41): the extracted text reads "+ (d + e/s) F(s) yc". Dividing (A22) by s gives
//    yc = q/(A s) - (1/Kh + 1/(Ch s)) f, i.e. (A27) with f = F(s) yc (A30): the sign is MINUS. The
//    force the table takes compresses the oil column and bleeds flow, so the actuator falls short
//    of the "ideal" displacement yq.
//  * (A38) rebuilt with that sign (see hydraulic_ls_rows below): with V(jw)/(jw) = vr + j vi (A36)
//    and F(jw) H(jw) = nr + j ni (A37),
//        hr = vr g - nr d - (ni/w) e
//        hi = vi g - ni d + (nr/w) e.
//    (The extracted matrix has the opposite sign on the d and e columns, consistent with its "+".)
//  * (A15) rebuilt from (A13) with s = jw and G = ÿa/yc = gr + j gi (A11):
//        [ w^2 (w^2 + gr) ]   [ -w^2 gr   -w gi           w^2 + gr ] [a]
//        [ w^2 gi         ] = [ -w^2 gi    w (w^2 + gr)   gi       ] [b]
//                                                                    [c]
//    which agrees with the extracted text.
//
// Everything is templated on the scalar T (double or ceres::Jet); complex values are explicit
// (re, im) pairs (complex_pair.h).

#include <cmath>

#include "models/core/parameter_info.h"
#include "models/linear/complex_pair.h"

namespace hydroid::linear {

// ---------------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------------

/// Valve spool dynamics, paper eq. (17).
template <typename T>
struct ValveDynamicsParams {
  T natural_frequency;  ///< wnv [rad/s], > 0; paper eq. (17)
  T damping_ratio;      ///< zeta_v [-], > 0; paper eq. (17)
  T delay;              ///< D [s], >= 0; paper eq. (17)
};

/// Mounting, pushrod and table of one actuator, paper Appendix Fig. (A1)-(A3).
template <typename T>
struct MechanicalParams {
  T table_mass;         ///< Mt [kg], > 0; table (and specimen) mass seen by this actuator; known (Table 2)
  T mount_stiffness;    ///< Km [N/m], > 0; cylinder mounting stiffness; paper eq. (A2)
  T mount_damping;      ///< Cm [N s/m], >= 0; cylinder mounting damping; paper eq. (A2)
  T pushrod_stiffness;  ///< Kp [N/m], > 0; joints/pushrod stiffness; paper eq. (A3)
  T pushrod_damping;    ///< Cp [N s/m], >= 0; joints/pushrod damping; paper eq. (A3)
};

/// The three coefficients of the linear-in-parameter mechanical equation (A13).
template <typename T>
struct MechanicalCoefficients {
  T a;  ///< a = Kp/Km [-]; paper eq. (A13)
  T b;  ///< b = Cp/Mt [1/s]; paper eq. (A13)
  T c;  ///< c = Kp/Mt [1/s^2]; paper eq. (A13)
};

/// Physical hydraulic parameters of one actuator at mid-stroke, paper eqs. (A20)-(A28).
template <typename T>
struct HydraulicParams {
  T piston_area;         ///< A [m^2], > 0; Table 2: 127 cm^2
  T half_volume;         ///< V [m^3], > 0; oil volume one side at mid-stroke; Table 2: 700 cm^3
  T bulk_modulus;        ///< B [Pa], > 0; effective bulk modulus; eq. (A23)
  T leakage;             ///< Cl [m^3/(s Pa)], >= 0; cross-piston leakage; Table 2: 11.9e-12
  T bleed;               ///< Cb [m^3/(s Pa^0.5)], >= 0; cross-port bleed coefficient; eq. (1)
  T nominal_pressure;    ///< dP [Pa], > 0; differential at which phi is linearised; eq. (A21), paper: 70 bar
  T flow_coefficient;    ///< Kv [m^3/(s Pa^0.5)], > 0; valve flow coefficient; eqs. (12), (A25)
  T supply_pressure;     ///< Ps [Pa], > Pr; Table 2: 275 bar
  T return_pressure;     ///< Pr [Pa], >= 0; Table 2: 5 bar
};

/// The three coefficients of the linear-in-parameter actuator equation (A32)-(A33).
template <typename T>
struct ActuatorCoefficients {
  T g;  ///< g = Kv/A sqrt((Ps - Pr)/2) [m/s per unit u]; paper eq. (A33)
  T d;  ///< d = 1/Kh [m/N]; paper eq. (A33)
  T e;  ///< e = 1/Ch [m/(N s)]; paper eq. (A33)
};

/// Parameter tables (name, symbol, unit, default, bounds, scale, source, description). Defaults are
/// the values of Table 2 where the paper gives them, and otherwise plausible values for a 127 cm^2
/// actuator of a 23 t table, marked "assumed" (the truth of tests/frequency/frf_fit_test).
inline constexpr ParameterInfo kValveDynamicsTable[] = {
    {"valve.natural_frequency", "wnv", "rad/s", 2.0 * 3.141592653589793 * 90.0, 2.0 * 3.141592653589793 * 5.0,
     2.0 * 3.141592653589793 * 2000.0, 500.0, "paper eq. (17); value assumed (Fig. 10 shape)",
     "third-stage spool natural frequency"},
    {"valve.damping_ratio", "zeta_v", "-", 0.7, 0.05, 5.0, 1.0, "paper eq. (17); value assumed",
     "third-stage spool damping ratio"},
    {"valve.delay", "D", "s", 2.0e-3, 0.0, 0.05, 1e-3, "paper eq. (17); value assumed", "pure delay of the valve"},
};

inline constexpr ParameterInfo kMechanicalTable[] = {
    {"table.mass", "Mt", "kg", 23000.0 / 4.0, 1.0, 1e6, 1e4,
     "Table 2 (23 t); share per actuator 23 t / 4 assumed", "table mass seen by one actuator (known)"},
    {"mount.stiffness", "Km", "N/m", 1.0e9, 1e6, 1e12, 1e9, "paper eq. (A2); value assumed", "cylinder mounting stiffness"},
    {"mount.damping", "Cm", "N s/m", 1.7e5, 0.0, 1e9, 1e5, "paper eqs. (A2), (A12); value assumed",
     "cylinder mounting damping (weakly identifiable)"},
    {"pushrod.stiffness", "Kp", "N/m", 2.0e9, 1e6, 1e12, 1e9, "paper eq. (A3); value assumed", "joint/pushrod stiffness"},
    {"pushrod.damping", "Cp", "N s/m", 3.4e5, 0.0, 1e9, 1e5, "paper eqs. (A3), (A12); value assumed", "joint/pushrod damping"},
};

inline constexpr ParameterInfo kHydraulicTable[] = {
    {"cylinder.piston_area", "A", "m^2", 127e-4, 1e-6, 1.0, 1e-2, "Table 2", "piston area (known)"},
    {"cylinder.half_volume", "V", "m^3", 700e-6, 1e-8, 1.0, 1e-3, "Table 2", "oil volume one side at mid-stroke (known)"},
    {"cylinder.bulk_modulus", "B", "Pa", 1.4e9, 1e7, 3e9, 1e9, "paper eq. (A23); value assumed", "effective bulk modulus"},
    {"cylinder.leakage_coefficient", "Cl", "m^3/(s Pa)", 11.9e-12, 0.0, 1e-8, 1e-11, "Table 2 (5 l/min at 70 bar)", "cross-piston leakage (known)"},
    {"cylinder.bleed_coefficient", "Cb", "m^3/(s Pa^0.5)", 2.5e-7, 0.0, 1e-4, 1e-7, "paper eqs. (1), (A24); value assumed", "cross-port bleed coefficient"},
    {"cylinder.nominal_pressure", "dP", "Pa", 70e5, 1e3, 1e8, 1e6, "paper Sec. 4 (70 bar)", "differential where the bleed is linearised"},
    {"valve.flow_coefficient", "Kv", "m^3/(s Pa^0.5)", 1.73e-6, 1e-10, 1e-3, 1e-6, "paper eqs. (12), (A25); value assumed",
     "valve flow coefficient"},
    {"supply.pressure", "Ps", "Pa", 275e5, 1e5, 1e8, 1e7, "Table 2", "supply pressure (known)"},
    {"supply.return_pressure", "Pr", "Pa", 5e5, 0.0, 1e7, 1e5, "Table 2", "return pressure (known)"},
};

// ---------------------------------------------------------------------------------------------
// Declarations
// ---------------------------------------------------------------------------------------------

/// V(jw) = e^{-jwD} / (1 - (w/wnv)^2 + j 2 zeta_v w/wnv), paper eq. (17). w [rad/s].
template <typename T>
ComplexPair<T> valve_response(const T& w, const ValveDynamicsParams<T>& p);

/// t = Cm/Km = Cp/Kp [s] (A12) as it follows from the fitted pushrod values: t = Cp/Kp = b/c.
template <typename T>
T damping_time_constant(const MechanicalParams<T>& p);

/// G(jw) = ÿa/yc = s^2 ya/yc at s = jw (A8), for independent Cm, Km, Cp, Kp (A12 not assumed).
template <typename T>
ComplexPair<T> piston_acceleration_response(const T& w, const MechanicalParams<T>& p);

/// F(jw) = f/yc from (A29) for independent Cm, Km, Cp, Kp; equals (A31) when Cm/Km = Cp/Kp.
template <typename T>
ComplexPair<T> table_force_response(const T& w, const MechanicalParams<T>& p);

/// a, b, c of (A13) from physical values (exact only when Cm/Km = Cp/Kp, A12).
template <typename T>
MechanicalCoefficients<T> mechanical_coefficients(const MechanicalParams<T>& p);

/// Km = Kp/a, Kp = c Mt, Cp = b Mt, t = b/c, Cm = t Km (A12-A13), given the known Mt.
template <typename T>
MechanicalParams<T> mechanical_from_coefficients(const MechanicalCoefficients<T>& k, const T& table_mass);

/// Kh = 2 B A^2 / V [N/m], paper eq. (A23).
template <typename T>
T hydraulic_stiffness(const HydraulicParams<T>& p);

/// Cb/(2 sqrt(dP)) [m^3/(s Pa)]: slope of Cb phi(dp) at dp = dP > 0 (A21, square root restored).
template <typename T>
T linearised_bleed(const HydraulicParams<T>& p);

/// Ch = A^2 / (Cl + Cb/(2 sqrt(dP))) [N s/m], paper eq. (A24) (square root restored).
template <typename T>
T series_damping(const HydraulicParams<T>& p);

/// g = Kv/A sqrt((Ps - Pr)/2) [m/s per unit u], paper eqs. (A28), (A33).
template <typename T>
T velocity_gain(const HydraulicParams<T>& p);

/// g, d = 1/Kh, e = 1/Ch, paper eq. (A33).
template <typename T>
ActuatorCoefficients<T> actuator_coefficients(const HydraulicParams<T>& p);

/// B = Kh V / (2 A^2), inverse of (A23).
template <typename T>
T bulk_modulus_from_stiffness(const T& Kh, const T& piston_area, const T& half_volume);

/// Cb = 2 sqrt(dP) (A^2/Ch - Cl), inverse of (A24). Negative if Ch exceeds A^2/Cl (the data show
/// less damping than the known leakage alone): the caller reports that.
template <typename T>
T bleed_from_damping(const T& Ch, const T& piston_area, const T& leakage, const T& nominal_pressure);

/// Kv = g A / sqrt((Ps - Pr)/2), inverse of (A33).
template <typename T>
T flow_coefficient_from_gain(const T& g, const T& piston_area, const T& supply_pressure, const T& return_pressure);

/// H(jw) = yc/u = g V/(jw) / (1 + (d + e/(jw)) F(jw)), from (A27)-(A32) with the corrected sign.
template <typename T>
ComplexPair<T> actuator_response(const T& w, const ComplexPair<T>& valve, const ComplexPair<T>& table_force,
                                 const ActuatorCoefficients<T>& k);

/// One frequency's rows of a real 2x3 linear system  rows · [p0 p1 p2]^T = rhs.
struct LsRows {
  double m[2][3];
  double rhs[2];
};

/// (A15): rows for [a b c] at w [rad/s] from the measured G(jw) = gr + j gi.
LsRows mechanical_ls_rows(double w, double gr, double gi);

/// (A38) with the corrected sign: rows for [g d e] at w from V(jw) (known), F(jw) (known) and the
/// measured H(jw).
LsRows hydraulic_ls_rows(double w, const ComplexPair<double>& valve, const ComplexPair<double>& table_force,
                         const ComplexPair<double>& measured);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename T>
ComplexPair<T> valve_response(const T& w, const ValveDynamicsParams<T>& p) {
  const T r = w / p.natural_frequency;
  const ComplexPair<T> lag_denominator(T(1) - r * r, T(2) * p.damping_ratio * r);
  return unit_phasor(T(-(w * p.delay))) / lag_denominator;
}

template <typename T>
T damping_time_constant(const MechanicalParams<T>& p) {
  return p.pushrod_damping / p.pushrod_stiffness;
}

template <typename T>
ComplexPair<T> piston_acceleration_response(const T& w, const MechanicalParams<T>& p) {
  // (A8): s^2 (1 + Mt s^2/Zp) yc = (1 + Mt s^2/Zm + Mt s^2/Zp) ÿa, Zm = Cm s + Km, Zp = Cp s + Kp.
  // Multiplied through by Zm Zp to keep one division:
  //   G = s^2 Zm (Zp + Mt s^2) / (Zm Zp + Mt s^2 (Zm + Zp)).
  const ComplexPair<T> s2(-(w * w), T(0));
  const ComplexPair<T> zm(p.mount_stiffness, w * p.mount_damping);
  const ComplexPair<T> zp(p.pushrod_stiffness, w * p.pushrod_damping);
  const ComplexPair<T> mts2 = p.table_mass * s2;
  return (s2 * zm * (zp + mts2)) / (zm * zp + mts2 * (zm + zp));
}

template <typename T>
ComplexPair<T> table_force_response(const T& w, const MechanicalParams<T>& p) {
  // (A29): f = yc / (1/(Mt s^2) + 1/Zm + 1/Zp) = Mt s^2 Zm Zp / (Zm Zp + Mt s^2 (Zm + Zp)).
  // With Zm = Km (t s + 1), Zp = Kp (t s + 1) this is (A31):
  //   Mt s^2 (t s + 1) / ((1/Km + 1/Kp) Mt s^2 + t s + 1).
  const ComplexPair<T> s2(-(w * w), T(0));
  const ComplexPair<T> zm(p.mount_stiffness, w * p.mount_damping);
  const ComplexPair<T> zp(p.pushrod_stiffness, w * p.pushrod_damping);
  const ComplexPair<T> mts2 = p.table_mass * s2;
  return (mts2 * zm * zp) / (zm * zp + mts2 * (zm + zp));
}

template <typename T>
MechanicalCoefficients<T> mechanical_coefficients(const MechanicalParams<T>& p) {
  return {p.pushrod_stiffness / p.mount_stiffness, p.pushrod_damping / p.table_mass,
          p.pushrod_stiffness / p.table_mass};
}

template <typename T>
MechanicalParams<T> mechanical_from_coefficients(const MechanicalCoefficients<T>& k, const T& table_mass) {
  MechanicalParams<T> p;
  p.table_mass = table_mass;
  p.pushrod_stiffness = k.c * table_mass;
  p.pushrod_damping = k.b * table_mass;
  p.mount_stiffness = p.pushrod_stiffness / k.a;
  p.mount_damping = (k.b / k.c) * p.mount_stiffness;  // (A12): Cm = t Km, t = Cp/Kp = b/c
  return p;
}

template <typename T>
T hydraulic_stiffness(const HydraulicParams<T>& p) {
  return T(2) * p.bulk_modulus * p.piston_area * p.piston_area / p.half_volume;
}

template <typename T>
T linearised_bleed(const HydraulicParams<T>& p) {
  using std::sqrt;
  return p.bleed / (T(2) * sqrt(p.nominal_pressure));
}

template <typename T>
T series_damping(const HydraulicParams<T>& p) {
  return p.piston_area * p.piston_area / (p.leakage + linearised_bleed(p));
}

template <typename T>
T velocity_gain(const HydraulicParams<T>& p) {
  using std::sqrt;
  return p.flow_coefficient / p.piston_area * sqrt((p.supply_pressure - p.return_pressure) / T(2));
}

template <typename T>
ActuatorCoefficients<T> actuator_coefficients(const HydraulicParams<T>& p) {
  return {velocity_gain(p), T(1) / hydraulic_stiffness(p), T(1) / series_damping(p)};
}

template <typename T>
T bulk_modulus_from_stiffness(const T& Kh, const T& piston_area, const T& half_volume) {
  return Kh * half_volume / (T(2) * piston_area * piston_area);
}

template <typename T>
T bleed_from_damping(const T& Ch, const T& piston_area, const T& leakage, const T& nominal_pressure) {
  using std::sqrt;
  return T(2) * sqrt(nominal_pressure) * (piston_area * piston_area / Ch - leakage);
}

template <typename T>
T flow_coefficient_from_gain(const T& g, const T& piston_area, const T& supply_pressure, const T& return_pressure) {
  using std::sqrt;
  return g * piston_area / sqrt((supply_pressure - return_pressure) / T(2));
}

template <typename T>
ComplexPair<T> actuator_response(const T& w, const ComplexPair<T>& valve, const ComplexPair<T>& table_force,
                                 const ActuatorCoefficients<T>& k) {
  const ComplexPair<T> s = jw(w);
  const ComplexPair<T> one(T(1), T(0));
  const ComplexPair<T> compliance = ComplexPair<T>(k.d) + ComplexPair<T>(k.e) / s;  // d + e/s
  return (k.g * (valve / s)) / (one + compliance * table_force);
}

inline LsRows mechanical_ls_rows(double w, double gr, double gi) {
  const double w2 = w * w;
  LsRows r{};
  r.m[0][0] = -w2 * gr;
  r.m[0][1] = -w * gi;
  r.m[0][2] = w2 + gr;
  r.m[1][0] = -w2 * gi;
  r.m[1][1] = w * (w2 + gr);
  r.m[1][2] = gi;
  r.rhs[0] = w2 * (w2 + gr);
  r.rhs[1] = w2 * gi;
  return r;
}

inline LsRows hydraulic_ls_rows(double w, const ComplexPair<double>& valve, const ComplexPair<double>& table_force,
                                const ComplexPair<double>& measured) {
  const ComplexPair<double> v = valve / jw(w);            // (A36)
  const ComplexPair<double> n = table_force * measured;   // (A37)
  LsRows r{};
  r.m[0][0] = v.re;
  r.m[0][1] = -n.re;
  r.m[0][2] = -n.im / w;
  r.m[1][0] = v.im;
  r.m[1][1] = -n.im;
  r.m[1][2] = n.re / w;
  r.rhs[0] = measured.re;
  r.rhs[1] = measured.im;
  return r;
}

}  // namespace hydroid::linear
