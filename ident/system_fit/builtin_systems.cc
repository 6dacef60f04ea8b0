// The toolkit's systems in the system-fit registry. Registration happens on first lookup
// (find_system_fit calls register_builtin_system_fits), so nothing depends on static
// initialisation order, and calling the per-system functions keeps their object files linked
// although the library is static.

namespace hydroid::system_fit {

bool register_boom_fit();
bool register_actuator_fit();

void register_builtin_system_fits() {
  static const bool done = register_boom_fit() && register_actuator_fit();
  (void)done;
}

}  // namespace hydroid::system_fit
