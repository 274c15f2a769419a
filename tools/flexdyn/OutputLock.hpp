#pragma once
// The commands' lock on the file they write: solve::OutputLock (solve/OutputLock.hpp), which the
// scenario's component cache takes too.

#include "solve/OutputLock.hpp"

namespace flexdyn::cli {

using solve::OutputLock;

} // namespace flexdyn::cli
