// Allowed: the route pipeline uses smoothing.
#include "engine/smooth/bspline.hpp"
#include "engine/global/astar.hpp"
