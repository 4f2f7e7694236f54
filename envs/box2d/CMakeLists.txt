# The Box2D backends (cipg::envs_box2d). The problems with a Box2D backend, in listing order: each
# is envs/box2d/<problem>.{h,cc} (its Box2D dynamics and its register_box2d_<problem>(), which
# register_box2d_environments() calls). No Box2D type leaves the .cc files. Installed: registry.h
# only (the backends are built through the registry).
set(problems mountain_car)

cipg_backend_registry(${CMAKE_CURRENT_BINARY_DIR}/registrations.cc box2d ${problems})
list(TRANSFORM problems APPEND .cc OUTPUT_VARIABLE sources)
add_library(cipg_envs_box2d STATIC ${sources} ${CMAKE_CURRENT_BINARY_DIR}/registrations.cc)
cipg_library(cipg_envs_box2d envs_box2d HEADERS registry.h)
target_link_libraries(cipg_envs_box2d PUBLIC cipg_envs PRIVATE box2d::box2d)
