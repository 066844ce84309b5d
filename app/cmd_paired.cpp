// `chuteflow paired`.
#include "app/commands.hpp"

namespace cf::app {

int run_paired(const CommonArgs&) { return not_available("paired"); }

}  // namespace cf::app
