// The toolkit's systems in the system-fit registry. Registration happens on first lookup
// (find_system_fit calls register_builtin_system_fits), so nothing depends on static
// initialisation order or on the linker keeping an unreferenced object file.

#include "ident/system_fit/system_fitter.h"

namespace hydroid::system_fit {

void register_builtin_system_fits() {
  static const bool done = [] { return true; }();
  (void)done;
}

}  // namespace hydroid::system_fit
