# The task table: per problem, its protocol, feature layout, metrics, backends and cost. Built on
# envs/ and algorithms/; the run engine, the paper and sweeps read it.
add_library(cipg_tasks STATIC task.cc task_table.cc chain_values.cc)
# Not installed: task_table.h (the built-in entries; user code adds tasks with register_task).
cipg_library(cipg_tasks tasks HEADERS task.h)
target_link_libraries(cipg_tasks PUBLIC cipg_algorithms)
