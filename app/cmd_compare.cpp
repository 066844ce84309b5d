// `chuteflow compare`.
#include "app/commands.hpp"

namespace cf::app {

int run_compare(const CommonArgs&, const CompareArgs&) { return not_available("compare"); }

}  // namespace cf::app
