# The Bullet backends (cipg::envs_bullet): each problem's Bullet dynamics and the Bullet worlds
# behind them. Not installed: engines.h (the Bullet worlds; no Bullet type leaves engines.cc).
add_library(cipg_envs_bullet STATIC engines.cc pendulum.cc cartpole.cc acrobot.cc registry.cc)
cipg_library(cipg_envs_bullet envs_bullet HEADERS pendulum.h cartpole.h acrobot.h registry.h)
target_link_libraries(cipg_envs_bullet PUBLIC cipg_envs PRIVATE PkgConfig::BULLET)
