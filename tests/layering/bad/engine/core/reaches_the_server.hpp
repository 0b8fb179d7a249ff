// Breaks: the engine includes the server.
#include "server/app/map_store.hpp"
