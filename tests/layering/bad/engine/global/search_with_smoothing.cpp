// Breaks: engine/global includes smoothing, and JSON.
#include "engine/smooth/bspline.hpp"
#include <nlohmann/json.hpp>
