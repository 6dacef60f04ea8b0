#pragma once
// How a sampled input behaves between its samples.
//
//   zero_order  the value of sample k is held over [t_k, t_k+1): a command written by a digital
//               controller (valve command u, angle reference theta_ref), recorded as it was held.
//   linear      straight lines between samples: a continuous signal sampled (a measured supply
//               pressure pS, a load force).
//
// A data file declares the hold per column (sidecar "hold": {"u": "zero_order"}, or a
// configuration's experiment entry); standard_input_hold() gives the default of a signal name.

#include <optional>
#include <string>

namespace hydroid {

enum class InputHold { linear, zero_order };

inline const char* input_hold_name(InputHold hold) {
  return hold == InputHold::zero_order ? "zero_order" : "linear";
}

/// "zero_order" / "linear" -> the hold; nullopt for any other text.
inline std::optional<InputHold> input_hold_from_name(const std::string& name) {
  if (name == "zero_order") return InputHold::zero_order;
  if (name == "linear") return InputHold::linear;
  return std::nullopt;
}

/// The hold a signal has when nothing declares one: commands a controller writes (u, theta_ref and
/// the table's per-actuator commands u1..u9) are held; everything else is a sampled continuous signal.
inline InputHold standard_input_hold(const std::string& signal) {
  if (signal == "u" || signal == "theta_ref") return InputHold::zero_order;
  if (signal.size() == 2 && signal[0] == 'u' && signal[1] >= '1' && signal[1] <= '9') return InputHold::zero_order;
  return InputHold::linear;
}

}  // namespace hydroid
