// A study over MPI ranks (`mpirun -n P cdem study ...`): rank 0 prepares the folder, hands out
// realisations one at a time to ranks 1..P−1 as they ask (realisations differ in run time, so
// the order is dynamic), and merges at the end; each worker writes its records itself, to the
// shared folder. One rank runs the realisations itself on threads. Records are the same
// whatever the rank count: a realisation is a pure function of (cell config, realisation id).
#pragma once

#include "runner.hpp"

namespace cdem::study {

// Whether this process was started by mpirun/mpiexec (OpenMPI, MPICH, PMIx or Slurm's PMI
// variables): only then is MPI initialised, so that a plain `cdem study` never touches it.
bool launched_by_mpi();

// Whether cdem was built with MPI (CDEM_WITH_MPI).
bool mpi_available();

// Runs the study over the ranks of MPI_COMM_WORLD (MPI_Init and MPI_Finalize inside). On rank 0
// returns the outcome; on the other ranks an outcome with their own counts. A StudyError of the
// folder (another study) is raised on every rank.
StudyOutcome run_study_mpi(const ResolvedStudy& study, const std::filesystem::path& dir,
                           const RunOptions& options, const ProgressFn& progress, int* rank);

} // namespace cdem::study
