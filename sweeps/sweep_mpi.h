#pragma once
// The distributed sweep driver: `mpirun -n N cipg sweep SPEC` spreads a sweep's runs over MPI
// ranks with dynamic load balancing and writes one output folder from rank 0.
//
// Protocol (point-to-point on a duplicate of MPI_COMM_WORLD, errors returned, not fatal):
//   rank 0 reads the sweep file and prepares the output folder (as a local sweep would), then
//   broadcasts the file's text; every rank parses it into the same plan (checked by a hash of the
//   resolved cell configurations). Work units are (cell, run) pairs, handed out largest estimated
//   cost first. Each rank computes on worker threads; its main thread asks rank 0 for as many units
//   as it has idle threads, and sends each finished run back as its JSON run record. Rank 0 (whose
//   own worker threads take units from the same queue) writes each record and policy file
//   atomically as it arrives, so an interrupted or killed job loses only the runs in flight, and
//   `--resume` recomputes exactly those. When the queue is empty every rank reports done, rank 0
//   writes the tables, summary and figures, and all ranks meet in a barrier and finalise.
//   No MPI call ever blocks: waits are MPI_Test/MPI_Iprobe loops with short sleeps, so idle
//   ranks do not spin a core that other ranks on the node compute on.
//
// Faults: SIGINT/SIGTERM (mpirun forwards them to every rank) stop the job cleanly: runs in
// flight are abandoned, STATUS says what is missing, and the exit code is 130. A rank that stops
// on its own (its signal only) returns its unfinished units, which rank 0 hands out again. A rank
// that dies makes Open MPI abort the whole job (its default); if an MPI call on rank 0 returns an
// error first, rank 0 marks the folder incomplete and calls MPI_Abort. Either way every record
// already written stays valid, and the same command with --resume finishes the sweep.

#include <filesystem>
#include <vector>

#include "sweeps/sweep.h"

namespace cipg {

/// True if this build has the MPI driver (CMake option CIPG_WITH_MPI).
bool sweep_mpi_built();

/// True if an MPI launcher started this process: Open MPI's mpirun/mpiexec, MPICH/Intel MPI's
/// Hydra or Slurm's srun with PMI/PMIx (their rank environment variables are set).
bool started_by_mpi_launcher();

/// How one rank's part of a distributed sweep ended.
struct MpiSweepReport {
  int rank = 0;
  int ranks = 1;
  int threads = 1;           ///< worker threads of this rank
  SweepOutcome outcome;      ///< rank 0: what the sweep produced
  std::vector<size_t> runs_per_rank;  ///< rank 0: runs computed by each rank now
  bool interrupted = false;  ///< this rank stopped on SIGINT/SIGTERM
  bool failed = false;       ///< rank != 0: the sweep failed (rank 0 throws the reason)
};

/// Runs the sweep in `spec_file` over the ranks of MPI_COMM_WORLD into `out` (written by rank 0
/// only; other ranks need no file system). `options.runner.threads` is per rank; -1 means the
/// node's cores divided by its ranks. Initialises and finalises MPI. On rank 0, errors are
/// thrown (InputError for bad input) after the other ranks were told to stop.
MpiSweepReport run_sweep_mpi(const std::filesystem::path& spec_file, const std::filesystem::path& out,
                             const SweepOptions& options);

}  // namespace cipg
