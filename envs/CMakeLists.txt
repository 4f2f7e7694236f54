# Environments (docs/extending.md): the interface, the registry, the model template, the batch
# engine and one folder per problem in cipg_envs (Eigen only; Highway inside the SIMD kernels'
# .cc files); the physics backends, one library per engine, in envs/bullet/ and envs/box2d/. No
# algorithm, no GL.
#
# Each physics backend library links its engine PRIVATE: the engine's include paths and
# definitions (BT_USE_DOUBLE_PRECISION) reach only its .cc files, and the engine libraries reach
# its consumers as link-only dependencies. Imported targets' include directories are SYSTEM
# includes, so engine headers do not trip -Werror. A backend library adds its environments to the
# registry when its register_*_environments() is called (envs/bullet/registry.h,
# envs/box2d/registry.h): a static library's self-registering object would be dropped by the linker.

# The problems, in the registry's listing order. Each is a folder envs/<problem>/ holding its rules,
# its analytic model and its SIMD kernel (every .cc and .h in it; the headers are installed) whose
# register_<problem>() adds its analytic entries to the registry.
set(CIPG_PROBLEMS chain_walk pendulum mountain_car cartpole acrobot)

set(sources scene.cc environment.cc registry.cc env_text.cc batch_env.cc vector_env.cc simd_target.cc)
# env_text.h (the command line's text forms of states) is not installed
set(headers environment.h scene.h registry.h model.h batch_env.h simd_batch.h vector_env.h)
foreach(problem ${CIPG_PROBLEMS})
  file(GLOB problem_sources CONFIGURE_DEPENDS ${problem}/*.cc)
  file(GLOB problem_headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${problem}/*.h)
  list(APPEND sources ${problem_sources})
  list(APPEND headers ${problem_headers})
endforeach()
cipg_problem_registry(${CMAKE_CURRENT_BINARY_DIR}/problems.cc ${CIPG_PROBLEMS})
add_library(cipg_envs STATIC ${sources} ${CMAKE_CURRENT_BINARY_DIR}/problems.cc)
cipg_library(cipg_envs envs HEADERS ${headers})
# Highway stays inside the SIMD kernels' .cc files (no installed header includes it)
target_link_libraries(cipg_envs PUBLIC cipg_core Eigen3::Eigen PRIVATE hwy::hwy)

add_subdirectory(bullet)
add_subdirectory(box2d)

# cipg's own executables, tests and benchmarks link this object (not exported): it registers both
# physics backends before main, so they see every (environment, backend) pair as before the split.
add_library(cipg_all_backends OBJECT register_all_backends.cc)
target_link_libraries(cipg_all_backends PUBLIC cipg_envs_bullet cipg_envs_box2d PRIVATE cipg_options)
