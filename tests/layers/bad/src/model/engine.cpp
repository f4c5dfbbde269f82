#include "model/water.hpp"
#include <vector>
#include "control/closed_loop.hpp"
