// One headless context for the whole test run (creating one costs ~0.1 s).
#pragma once

#include "abcd/context.hpp"

namespace abcd::test {

inline Context& context()
{
    static Context instance = Context::create();
    return instance;
}

}  // namespace abcd::test
