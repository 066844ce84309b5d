// `chuteflow report`.
#include "app/commands.hpp"

namespace cf::app {

int run_report(const CommonArgs&) { return not_available("report"); }

}  // namespace cf::app
