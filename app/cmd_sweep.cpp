// `chuteflow sweep`.
#include "app/commands.hpp"

namespace cf::app {

int run_sweep(const CommonArgs&) { return not_available("sweep"); }

}  // namespace cf::app
