// `chuteflow sh`.
#include "app/commands.hpp"

namespace cf::app {

int run_sh(const CommonArgs&) { return not_available("sh"); }

}  // namespace cf::app
