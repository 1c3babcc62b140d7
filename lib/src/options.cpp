// The ranges of Options, checked before a query does any work: its table's
// (Options::for_each_option).
#include "abcd/options.hpp"

#include "option_checks.hpp"

namespace abcd {

void Options::validate() const { detail::check_options(*this, "option"); }

}  // namespace abcd
