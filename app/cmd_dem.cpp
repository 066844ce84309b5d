// `chuteflow dem`.
#include "app/commands.hpp"

namespace cf::app {

int run_dem(const CommonArgs&) { return not_available("dem"); }

}  // namespace cf::app
