# Sweeps (cipg sweep): plans (plan.cc); local threads, shards, merges and the folder lock (run.cc);
# cells.csv, summary.csv and figures (summary.cc); and the MPI driver. MPI is linked here only
# (its imported target's headers are system includes), so nothing else depends on it.
add_library(cipg_sweep STATIC plan.cc run.cc summary.cc sweep_mpi.cc)
target_link_libraries(cipg_sweep PUBLIC cipg_experiments PRIVATE $<BUILD_INTERFACE:cipg_options> tomlplusplus::tomlplusplus)
if(CIPG_WITH_MPI)
  target_link_libraries(cipg_sweep PRIVATE MPI::MPI_C)
  set_source_files_properties(sweep_mpi.cc PROPERTIES COMPILE_DEFINITIONS CIPG_WITH_MPI=1)
else()
  set_source_files_properties(sweep_mpi.cc PROPERTIES COMPILE_DEFINITIONS CIPG_WITH_MPI=0)
endif()
