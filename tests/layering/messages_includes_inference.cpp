// Not allowed: the bus values sit below every algorithm that produces them.
#include <phri/inference/theta_learner.hpp>
