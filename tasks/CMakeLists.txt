# The task table: per problem, its protocol, feature layout, metrics, backends and cost. Built on
# envs/ and algorithms/; the run engine, the paper and sweeps read it.
add_library(cipg_tasks STATIC task.cc task_table.cc chain_values.cc)
cipg_library(cipg_tasks tasks HEADERS task.h task_table.h)
target_link_libraries(cipg_tasks PUBLIC cipg_algorithms)
