// Threads inside one realisation (OpenMP). The step's stages split their loops over this many
// threads; every stage gives the same bits at any count (core/step.hpp says how), so the count is
// a property of the run's machine, not of its settings: it is not a config key, and no output
// records it. One thread by default: a study runs its realisations side by side instead, which
// needs no synchronisation at all (studies/runner.hpp).
#pragma once

namespace cdem::parallel {

// The number of threads the step uses from now on, in this process; n ≤ 1 means one.
void set_threads(int n);
int threads();

} // namespace cdem::parallel
