// An interval [low, high] of a parameter: the confidence intervals of stats/.
#pragma once

namespace cdem::stats {

struct Interval {
    double low = 0.0;
    double high = 0.0;
};

} // namespace cdem::stats
