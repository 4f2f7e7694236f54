# The Box2D backends (cipg::envs_box2d): each problem's Box2D dynamics. No Box2D type leaves the .cc files.
add_library(cipg_envs_box2d STATIC mountain_car.cc registry.cc)
cipg_library(cipg_envs_box2d envs_box2d HEADERS mountain_car.h registry.h)
target_link_libraries(cipg_envs_box2d PUBLIC cipg_envs PRIVATE box2d::box2d)
