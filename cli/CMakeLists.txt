# The command line: the `cipg` subcommands as a library (cipg_cli, cipg::cli, entry point
# cli/cli.h; the option structs and plumbing in commands.h stay internal) and the `cipg`
# executable, a thin main over it.
add_library(cipg_cli STATIC app.cc cmd_envs.cc cmd_rollout.cc cmd_run.cc cmd_figure.cc cmd_reproduce.cc cmd_sweep.cc
                            cmd_render.cc)
add_library(cipg::cli ALIAS cipg_cli)
set_target_properties(cipg_cli PROPERTIES EXPORT_NAME cli)
target_link_libraries(cipg_cli PRIVATE cipg_paper cipg_sweep cipg_render cipg_envs_bullet cipg_envs_box2d cipg_options
                                       CLI11::CLI11)

add_executable(cipg main.cc)
target_link_libraries(cipg PRIVATE cipg_cli cipg_options)
