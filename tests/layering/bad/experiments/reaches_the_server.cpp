// Breach: the experiments are engine calls and tables; they know nothing of the server.
#include "server/app/map_store.hpp"
