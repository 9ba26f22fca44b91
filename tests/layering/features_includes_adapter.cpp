// Not allowed: features sits below the adapters (config/ names every service's loader).
#include <phri/config/sim_config.hpp>
